#include <algorithm>

#include "covey/algos/a2c.h"
#include "covey/algos/on_policy.h"
#include "covey/algos/ppo.h"
#include "covey/core/error.h"

namespace covey::algos {

namespace {

// The model follows the algorithm where the algorithm owns a choice (ValueNorm).
LearnerSetup with_value_norm(LearnerSetup setup) {
  setup.model.value_norm = setup.params.get_bool("value_norm");
  return setup;
}
LearnerSetup without_value_norm(LearnerSetup setup) {
  setup.model.value_norm = false;
  return setup;
}

}  // namespace

const std::vector<AlgorithmEntry>& algorithm_registry() {
  static const std::vector<AlgorithmEntry> entries = {
      {"ia2c", "independent advantage actor-critic, n-step targets, local critics (EPyMARL)", false,
       a2c_params(0.001, 0.01), [](const LearnerSetup& s) { return make_a2c(without_value_norm(s), false); }},
      {"ippo", "independent PPO: clipped surrogate, GAE, critics on local observations", false, ppo_params(25),
       [](const LearnerSetup& s) { return make_ppo(with_value_norm(s), false); }},
      {"maa2c", "advantage actor-critic with a centralised critic on the global state (EPyMARL)", true,
       a2c_params(0.01, 200), [](const LearnerSetup& s) { return make_a2c(without_value_norm(s), true); }},
      {"mappo", "multi-agent PPO: clipped surrogate, GAE, centralised critic on the global state", true,
       ppo_params(25), [](const LearnerSetup& s) { return make_ppo(with_value_norm(s), true); }},
  };
  return entries;
}

const AlgorithmEntry& find_algorithm(const std::string& name) {
  const auto& entries = algorithm_registry();
  auto it = std::find_if(entries.begin(), entries.end(), [&](const AlgorithmEntry& e) { return e.name == name; });
  if (it != entries.end()) return *it;
  std::vector<std::string> names;
  std::string list;
  for (const auto& e : entries) {
    names.push_back(e.name);
    list += (list.empty() ? "" : ", ") + e.name;
  }
  std::string msg = "unknown algorithm '" + name + "'";
  const std::string near = nearest_name(name, names);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  throw InputError(msg + "; valid algorithms: " + list);
}

}  // namespace covey::algos
