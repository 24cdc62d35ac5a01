// covey._policy: trained policies for Python (covey.load_policy in python/covey/policy.py), the
// package's only part that links LibTorch. The covey package imports it on first use, so
// `import covey` alone never loads LibTorch.
//
// A Policy (covey/policy/policy.h) acts greedily on numpy observations [M, agents, obs_size]:
// learned groups by their networks (a recurrent one with the hidden state the caller carries), a
// networked team through a TeamActor the caller's state holds. Errors are ValueErrors carrying
// covey's messages.
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "covey/core/error.h"
#include "python/src/errors.h"
#include "covey/policy/policy.h"

namespace py = pybind11;

namespace covey::python {
namespace {

using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A C-contiguous numpy array as a tensor over the same memory (valid while `a` lives).
torch::Tensor as_tensor(const py::array& a, torch::Dtype dtype) {
  std::vector<int64_t> shape(a.shape(), a.shape() + a.ndim());
  return torch::from_blob(const_cast<void*>(a.data()), shape, torch::TensorOptions().dtype(dtype));
}

template <class T>
py::array to_numpy(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kCPU).contiguous();
  py::array_t<T> out(std::vector<py::ssize_t>(c.sizes().begin(), c.sizes().end()));
  std::memcpy(out.mutable_data(), c.data_ptr(), sizeof(T) * static_cast<size_t>(c.numel()));
  return out;
}

// A networked team acting on M envs: the caller's state for that group.
struct TeamState {
  std::unique_ptr<policy::TeamActor> actor;
  bool acted = false;
};

class PyPolicy {
 public:
  explicit PyPolicy(const std::string& path) : policy_(policy::Policy::load(path)) {}

  const policy::Policy& policy() const { return policy_; }
  size_t group(const std::string& name) const {
    for (size_t g = 0; g < policy_.num_groups(); ++g) {
      if (policy_.group_name(g) == name) return g;
    }
    throw InputError("the policy has no group '" + name + "'");
  }
  std::vector<std::string> groups() const {
    std::vector<std::string> out;
    for (size_t g = 0; g < policy_.num_groups(); ++g) out.push_back(policy_.group_name(g));
    return out;
  }

  // Greedy actions of a learned group: obs [M, A, d]; mask [M, A, n] or None; hidden [M, A, H]
  // for a recurrent group (None: zeros). Returns (actions, the hidden state after this step or
  // None).
  py::tuple act(const std::string& name, const Floats& obs, const py::object& mask, const py::object& hidden,
                bool sample) {
    const size_t g = group(name);
    if (obs.ndim() != 3) throw InputError("group " + name + ": observations must be [envs, agents, obs_size]");
    torch::Tensor mask_t, hidden_t;
    py::array_t<uint8_t, py::array::c_style | py::array::forcecast> mask_a;
    Floats hidden_a;
    if (!mask.is_none()) {
      mask_a = mask.cast<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>();
      mask_t = as_tensor(mask_a, torch::kUInt8);
    }
    const bool recurrent = policy_.recurrent(g);
    if (recurrent) {
      if (hidden.is_none()) {
        hidden_t = policy_.initial_hidden(g, obs.shape(0));
      } else {
        hidden_a = hidden.cast<Floats>();
        hidden_t = as_tensor(hidden_a, torch::kFloat32).clone();
      }
    }
    torch::Tensor actions;
    {
      py::gil_scoped_release release;
      actions = policy_.act(g, as_tensor(obs, torch::kFloat32), mask_t, recurrent ? &hidden_t : nullptr, sample);
    }
    py::object out_hidden = recurrent ? py::object(to_numpy<float>(hidden_t)) : py::object(py::none());
    if (actions.scalar_type() == torch::kInt64) return py::make_tuple(to_numpy<int64_t>(actions), out_hidden);
    return py::make_tuple(to_numpy<float>(actions.to(torch::kFloat32)), out_hidden);
  }

  std::shared_ptr<TeamState> team(const std::string& name, int64_t envs, uint64_t seed) const {
    auto s = std::make_shared<TeamState>();
    s->actor = policy_.team_actor(group(name), envs, seed);
    return s;
  }

 private:
  policy::Policy policy_;
};

// A networked team's step: after its first, the previous step's ends [M] (nonzero where that
// episode ended) advance the team's state; then it acts on obs [M, A, d].
py::array team_act(TeamState& s, const Floats& obs, const py::object& ended, bool sample) {
  if (obs.ndim() != 3) throw InputError("a team's observations must be [envs, agents, obs_size]");
  torch::Tensor ended_t = torch::zeros({obs.shape(0)}, torch::kUInt8);
  if (!ended.is_none()) {
    auto e = ended.cast<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>();
    if (e.ndim() != 1 || e.shape(0) != obs.shape(0)) throw InputError("ended must be [envs]");
    ended_t = as_tensor(e, torch::kUInt8).clone();
  }
  torch::Tensor actions;
  {
    py::gil_scoped_release release;
    if (s.acted) s.actor->stepped(ended_t);
    actions = s.actor->act(as_tensor(obs, torch::kFloat32), sample);
    s.acted = true;
  }
  return to_numpy<int64_t>(actions);
}

}  // namespace
}  // namespace covey::python

PYBIND11_MODULE(_policy, m) {
  using covey::python::PyPolicy;
  using covey::python::TeamState;
  m.doc() = "covey's trained policies, native half (see covey.load_policy)";
  covey::python::translate_input_errors();
  py::class_<TeamState, std::shared_ptr<TeamState>>(m, "TeamState")
      .def("act", &covey::python::team_act, py::arg("obs"), py::arg("ended") = py::none(), py::arg("sample") = false);
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("checkpoint", [](const PyPolicy& p) { return p.policy().checkpoint(); })
      .def_property_readonly("env_name", [](const PyPolicy& p) { return p.policy().env_name(); })
      .def_property_readonly("env_params", [](const PyPolicy& p) { return p.policy().env_params(); })
      .def_property_readonly("env_steps", [](const PyPolicy& p) { return p.policy().env_steps(); })
      .def_property_readonly("groups", &PyPolicy::groups)
      .def("learned", [](const PyPolicy& p, const std::string& g) { return p.policy().learned(p.group(g)); })
      .def("recurrent", [](const PyPolicy& p, const std::string& g) { return p.policy().recurrent(p.group(g)); })
      .def("networked", [](const PyPolicy& p, const std::string& g) { return p.policy().networked(p.group(g)); })
      .def("act", &PyPolicy::act, py::arg("group"), py::arg("obs"), py::arg("mask") = py::none(),
           py::arg("hidden") = py::none(), py::arg("sample") = false)
      .def_static("seed", [](uint64_t seed) { torch::manual_seed(seed); }, py::arg("seed"),
                  "seeds the draws of act(sample=True) (LibTorch's default generator, process-wide)")
      .def("team", &PyPolicy::team, py::arg("group"), py::arg("envs"), py::arg("seed") = 0);
}
