// covey._envs: the native half of the Python package (python/covey/ is the other): the env
// registry as JSON, and VectorEnv with its buffers as numpy arrays that view covey's own memory
// (no copies; each array keeps its VectorEnv alive). It links the simulation layers only, never
// LibTorch, so a user's PyTorch in the same process cannot clash with it.
//
// Errors: covey's InputError becomes ValueError with covey's message. step() releases the GIL
// while the envs step.
#include <algorithm>
#include <cstdint>
#include <cstring>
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

// The single-env API's step in C++ (covey.make's ParallelEnv, python/covey/parallel.py, holds
// one): actions as {agent: action}, results as dicts of the agents that were live before the
// step or became active in it, observations copied. The rules are parallel.py's, which says them.
class ParallelCore {
 public:
  explicit ParallelCore(py::object vec) : owner_(std::move(vec)), e_(owner_.cast<PyVectorEnv&>()) {
    if (e_.num_envs() != 1) throw InputError("ParallelCore needs a VectorEnv of one env");
    const EnvSpec& spec = e_.env().spec();
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const AgentGroup& group = spec.groups[g];
      for (int64_t i = 0; i < group.num_agents(); ++i) {
        Agent a;
        a.name = group.agents[static_cast<size_t>(i)];
        a.key = py::str(a.name);
        a.group = static_cast<int>(g);
        a.slot = i;
        index_[a.name] = agents_.size();
        agents_.push_back(std::move(a));
      }
    }
    live_.assign(agents_.size(), 0);
  }

  py::list agents() const {
    py::list out;
    for (size_t k = 0; k < agents_.size(); ++k) {
      if (live_[k]) out.append(agents_[k].key);
    }
    return out;
  }
  bool over() const { return over_; }

  py::tuple reset(uint64_t seed) {
    e_.env().reset(seed);
    over_ = false;
    py::dict obs, infos;
    for (size_t k = 0; k < agents_.size(); ++k) {
      live_[k] = group(k).active[static_cast<size_t>(agents_[k].slot)];
      if (!live_[k]) continue;
      obs[agents_[k].key] = observation(k, false);
      infos[agents_[k].key] = info(k);
    }
    return py::make_tuple(obs, infos);
  }

  py::tuple step(const py::dict& actions) {
    bool any_live = false;
    for (char l : live_) any_live = any_live || l;
    if (over_ || !any_live) throw InputError("step() after the episode ended: call reset() first");
    for (const auto& [key, value] : actions) {
      const std::string name = py::str(key);
      const auto it = index_.find(name);
      if (it == index_.end()) throw InputError("action for unknown agent '" + name + "'; agents:" + names(false));
      if (!live_[it->second]) throw InputError("action for agent " + name + ", which is not live (live:" + names(true) + ")");
    }
    for (size_t k = 0; k < agents_.size(); ++k) {
      if (live_[k] && !actions.contains(agents_[k].key)) throw InputError("no action for live agent " + agents_[k].name);
    }
    fill_defaults();
    for (const auto& [key, value] : actions) write(index_.at(py::str(key)), py::reinterpret_borrow<py::object>(value));
    {
      py::gil_scoped_release release;
      e_.env().step();
    }
    over_ = e_.env().episode_ended()[0] != 0;
    py::dict obs, rewards, terminations, truncations, infos;
    for (size_t k = 0; k < agents_.size(); ++k) {
      const VectorEnv::Group& b = group(k);
      const size_t i = static_cast<size_t>(agents_[k].slot);
      const bool active_now = (over_ ? b.final_active[i] : b.active[i]) != 0;
      if (!live_[k] && !active_now) continue;
      const py::str& key = agents_[k].key;
      const bool ended = b.terminated[i] || b.truncated[i];
      obs[key] = observation(k, over_);
      rewards[key] = py::float_(b.reward[i]);
      terminations[key] = py::bool_(b.terminated[i] != 0);
      truncations[key] = py::bool_(b.truncated[i] != 0);
      infos[key] = info(k);
      live_[k] = !over_ && !ended && b.active[i];
    }
    if (over_) std::fill(live_.begin(), live_.end(), 0);
    return py::make_tuple(obs, rewards, terminations, truncations, infos);
  }

 private:
  struct Agent {
    std::string name;
    py::str key;
    int group = 0;
    int64_t slot = 0;
  };

  const VectorEnv::Group& group(size_t k) const { return e_.env().group(agents_[k].group); }
  const AgentGroup& spec(size_t k) const { return e_.env().spec().groups[static_cast<size_t>(agents_[k].group)]; }

  std::string names(bool live_only) const {
    std::string out;
    for (size_t k = 0; k < agents_.size(); ++k) {
      if (!live_only || live_[k]) out += " " + agents_[k].name;
    }
    return out;
  }

  py::array observation(size_t k, bool final) const {
    const AgentGroup& g = spec(k);
    const int64_t d = g.obs_size();
    const float* from = (final ? group(k).final_obs : group(k).obs).data() + agents_[k].slot * d;
    py::array_t<float> out(std::vector<py::ssize_t>(g.obs_shape.begin(), g.obs_shape.end()));
    std::memcpy(out.mutable_data(), from, sizeof(float) * static_cast<size_t>(d));
    return out;
  }

  py::dict info(size_t k) const {
    py::dict out;
    const AgentGroup& g = spec(k);
    if (!g.has_action_mask || over_) return out;
    const int64_t n = g.action_space.n();
    py::array_t<int8_t> mask(n);
    const uint8_t* from = group(k).action_mask.data() + agents_[k].slot * n;
    for (int64_t a = 0; a < n; ++a) mask.mutable_data()[a] = static_cast<int8_t>(from[a]);
    out["action_mask"] = mask;
    return out;
  }

  // Every agent's action slot gets a legal default first: inactive agents' actions are ignored.
  void fill_defaults() {
    for (size_t k = 0; k < agents_.size(); ++k) {
      const AgentGroup& g = spec(k);
      const int gi = agents_[k].group;
      if (g.action_space.is_discrete()) {
        int32_t first = 0;
        if (g.has_action_mask) {
          const uint8_t* m = group(k).action_mask.data() + agents_[k].slot * g.action_space.n();
          while (first + 1 < g.action_space.n() && !m[first]) ++first;
        }
        e_.env().discrete_actions(gi)[agents_[k].slot] = first;
      } else {
        const int64_t d = g.action_space.size();
        float* to = e_.env().box_actions(gi) + agents_[k].slot * d;
        for (int64_t j = 0; j < d; ++j) to[j] = std::clamp(0.0f, g.action_space.low()[static_cast<size_t>(j)],
                                                           g.action_space.high()[static_cast<size_t>(j)]);
      }
    }
  }

  void write(size_t k, const py::object& value) {
    const AgentGroup& g = spec(k);
    const std::string& name = agents_[k].name;
    const py::array a = py::array::ensure(value);
    const char kind = a ? a.dtype().kind() : 'O';
    if (g.action_space.is_discrete()) {
      if (!a || a.ndim() != 0) {
        throw InputError("agent " + name + ": action of shape " + (a ? shape_text(a) : std::string("?")) +
                         ", expected ()");
      }
      if (kind != 'i' && kind != 'u') {
        throw InputError("agent " + name + ": a Discrete action must be an integer, got " + std::string(py::repr(value)));
      }
      const int64_t v = a.attr("item")().cast<int64_t>();
      if (v < 0 || v >= g.action_space.n()) {
        throw InputError("agent " + name + ": action " + std::to_string(v) + " is outside Discrete(" +
                         std::to_string(g.action_space.n()) + ")");
      }
      e_.env().discrete_actions(agents_[k].group)[agents_[k].slot] = static_cast<int32_t>(v);
      return;
    }
    const auto& shape = g.action_space.shape();
    const bool same_shape = a && a.ndim() == static_cast<py::ssize_t>(shape.size()) &&
                            std::equal(shape.begin(), shape.end(), a.shape(),
                                       [](int64_t x, py::ssize_t y) { return x == static_cast<int64_t>(y); });
    if (!same_shape) {
      throw InputError("agent " + name + ": action of shape " + (a ? shape_text(a) : std::string("?")) +
                       ", expected " + shape_to_string(shape));
    }
    if (kind != 'f' && kind != 'i' && kind != 'u') {
      throw InputError("agent " + name + ": a Box action must be numbers, got " + std::string(py::repr(value)));
    }
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    float* to = e_.env().box_actions(agents_[k].group) + agents_[k].slot * g.action_space.size();
    for (py::ssize_t j = 0; j < values.size(); ++j) to[j] = static_cast<float>(values.data()[j]);
  }

  static std::string shape_text(const py::array& a) {
    return shape_to_string(std::vector<int64_t>(a.shape(), a.shape() + a.ndim()));
  }

  py::object owner_;  // keeps the VectorEnv alive
  PyVectorEnv& e_;
  std::vector<Agent> agents_;
  std::map<std::string, size_t> index_;
  std::vector<char> live_;
  bool over_ = false;
};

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
  py::class_<covey::python::ParallelCore>(m, "ParallelCore")
      .def(py::init<py::object>(), py::arg("vector_env"))
      .def_property_readonly("agents", &covey::python::ParallelCore::agents)
      .def_property_readonly("over", &covey::python::ParallelCore::over)
      .def("reset", &covey::python::ParallelCore::reset, py::arg("seed"))
      .def("step", &covey::python::ParallelCore::step, py::arg("actions"));
}
