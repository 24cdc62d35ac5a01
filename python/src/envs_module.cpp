// covey._envs: the native half of the Python package (python/covey/ is the other): the env
// registry as JSON, and VectorEnv with its buffers as numpy arrays that view covey's own memory
// (no copies; each array keeps its VectorEnv alive). It links the simulation layers only, never
// LibTorch, so a user's PyTorch in the same process cannot clash with it.
//
// Errors: covey's InputError becomes ValueError with covey's message. step() releases the GIL
// while the envs step.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "python/src/errors.h"
#include "covey/core/random.h"
#include "covey/env/catalog.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"

namespace py = pybind11;

namespace covey::python {
namespace {

class PyVectorEnv {
 public:
  PyVectorEnv(const std::string& name, const std::map<std::string, std::string>& params, int64_t num_envs,
              int threads, uint64_t seed)
      : factory_(name, params), env_(factory_, check_count(num_envs), seed, check_threads(threads)) {
    spec_json_ = env_catalog_json(find_env(name), factory_.spec()).dump();
  }

  const std::string& spec_json() const { return spec_json_; }
  VectorEnv& env() { return env_; }
  int64_t num_envs() const { return env_.num_envs(); }
  bool strict_actions() const { return factory_.strict_actions(); }
  int64_t index(int64_t k) const {
    if (k < 0 || k >= env_.num_envs()) {
      throw InputError("env index " + std::to_string(k) + " is out of range [0, " + std::to_string(env_.num_envs()) + ")");
    }
    return k;
  }

 private:
  static int64_t check_count(int64_t n) {
    if (n < 1 || n > (1 << 20)) throw InputError("num_envs = " + std::to_string(n) + " must be in [1, 1048576]");
    return n;
  }
  static int check_threads(int n) {
    if (n < 1 || n > 1024) throw InputError("threads = " + std::to_string(n) + " must be in [1, 1024]");
    return n;
  }

  EnvFactory factory_;
  VectorEnv env_;
  std::string spec_json_;
};

// A numpy array over `data` that keeps `owner` alive; read-only unless `writable`.
template <class T>
py::array view(const py::object& owner, const T* data, std::vector<py::ssize_t> shape, bool writable = false) {
  py::array_t<T> a(std::move(shape), const_cast<T*>(data), owner);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

const AgentGroup& group_of(PyVectorEnv& e, int g) {
  const auto& groups = e.env().spec().groups;
  if (g < 0 || g >= static_cast<int>(groups.size())) {
    throw InputError("group index " + std::to_string(g) + " is out of range [0, " + std::to_string(groups.size()) + ")");
  }
  return groups[static_cast<size_t>(g)];
}

std::vector<py::ssize_t> agents_shape(PyVectorEnv& e, const AgentGroup& g) {
  return {static_cast<py::ssize_t>(e.num_envs()), static_cast<py::ssize_t>(g.num_agents())};
}

std::vector<py::ssize_t> with(std::vector<py::ssize_t> shape, const std::vector<int64_t>& tail) {
  for (int64_t d : tail) shape.push_back(static_cast<py::ssize_t>(d));
  return shape;
}

// Group g's buffer `which` (obs, final_obs, reward, terminated, truncated, active, final_active,
// action_mask) as an array; action_mask is None for a group without masks.
py::object group_buffer(const py::object& self, int g, const std::string& which) {
  PyVectorEnv& e = self.cast<PyVectorEnv&>();
  const AgentGroup& spec = group_of(e, g);
  const VectorEnv::Group& b = e.env().group(g);
  const auto shape = agents_shape(e, spec);
  if (which == "obs") return view(self, b.obs.data(), with(shape, spec.obs_shape));
  if (which == "final_obs") return view(self, b.final_obs.data(), with(shape, spec.obs_shape));
  if (which == "reward") return view(self, b.reward.data(), shape);
  if (which == "terminated") return view(self, b.terminated.data(), shape);
  if (which == "truncated") return view(self, b.truncated.data(), shape);
  if (which == "active") return view(self, b.active.data(), shape);
  if (which == "final_active") return view(self, b.final_active.data(), shape);
  if (which == "action_mask") {
    if (!spec.has_action_mask) return py::none();
    return view(self, b.action_mask.data(), with(shape, {spec.action_space.n()}));
  }
  throw InputError("unknown buffer '" + which + "'");
}

// Group g's action buffer, which the caller fills before step(): int32 [B, A] for a Discrete
// group, float32 [B, A, action shape...] for a Box one.
py::object action_buffer(const py::object& self, int g) {
  PyVectorEnv& e = self.cast<PyVectorEnv&>();
  const AgentGroup& spec = group_of(e, g);
  const auto shape = agents_shape(e, spec);
  if (spec.action_space.is_discrete()) return view(self, e.env().discrete_actions(g), shape, true);
  return view(self, e.env().box_actions(g), with(shape, spec.action_space.shape()), true);
}

py::object env_buffer(const py::object& self, const std::string& which) {
  PyVectorEnv& e = self.cast<PyVectorEnv&>();
  const EnvSpec& spec = e.env().spec();
  const std::vector<py::ssize_t> b = {static_cast<py::ssize_t>(e.num_envs())};
  if (which == "state") return view(self, e.env().state().data(), with(b, spec.state_shape));
  if (which == "final_state") return view(self, e.env().final_state().data(), with(b, spec.state_shape));
  if (which == "metrics") return view(self, e.env().metrics().data(), with(b, {spec.num_metrics()}));
  if (which == "final_metrics") return view(self, e.env().final_metrics().data(), with(b, {spec.num_metrics()}));
  if (which == "episode_ended") return view(self, e.env().episode_ended().data(), b);
  throw InputError("unknown buffer '" + which + "'");
}

std::string catalog() {
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const EnvEntry& entry : env_registry()) all.push_back(env_catalog_json(entry, EnvFactory(entry.name, {}).spec()));
  return all.dump();
}

}  // namespace
}  // namespace covey::python

PYBIND11_MODULE(_envs, m) {
  using covey::python::PyVectorEnv;
  m.doc() = "covey's envs, native half: the registry and VectorEnv over numpy views (see the covey package)";
  covey::python::translate_input_errors();
  m.def("catalog", &covey::python::catalog, "every registered env with its default parameters, as JSON");
  m.def("env_names", [] {
    std::vector<std::string> names;
    for (const covey::EnvEntry& e : covey::env_registry()) names.push_back(e.name);
    return names;
  });
  m.def("derive_seed", [](uint64_t root, uint64_t stream) { return covey::derive_seed(root, stream); },
        "an independent seed from a root seed and a stream index (covey/core/random.h)");
  py::class_<PyVectorEnv>(m, "VectorEnv")
      .def(py::init<const std::string&, const std::map<std::string, std::string>&, int64_t, int, uint64_t>(),
           py::arg("name"), py::arg("params"), py::arg("num_envs"), py::arg("threads"), py::arg("seed"))
      .def_property_readonly("spec_json", &PyVectorEnv::spec_json)
      .def_property_readonly("num_envs", &PyVectorEnv::num_envs)
      .def_property_readonly("strict_actions", &PyVectorEnv::strict_actions)
      .def("reset", [](PyVectorEnv& e, uint64_t seed) { e.env().reset(seed); }, py::arg("seed"))
      .def("step",
           [](PyVectorEnv& e) {
             py::gil_scoped_release release;
             e.env().step();
           })
      .def("group_buffer", &covey::python::group_buffer, py::arg("group"), py::arg("which"))
      .def("action_buffer", &covey::python::action_buffer, py::arg("group"))
      .def("env_buffer", &covey::python::env_buffer, py::arg("which"))
      .def("save_state", [](PyVectorEnv& e) { return e.env().save_state().dump(); })
      .def("load_state",
           [](PyVectorEnv& e, const std::string& s) {
             nlohmann::json state;
             try {
               state = nlohmann::json::parse(s);
             } catch (const nlohmann::json::exception& error) {
               throw covey::InputError(std::string("state: not JSON: ") + error.what());
             }
             e.env().load_state(state);
           })
      .def("frame", [](PyVectorEnv& e, int64_t k) { return e.env().env(e.index(k)).frame().dump(); }, py::arg("env"));
}
