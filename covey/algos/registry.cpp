#include <algorithm>

#include "covey/algos/a2c.h"
#include "covey/algos/networked/networked.h"
#include "covey/algos/on_policy.h"
#include "covey/algos/registry.h"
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
  static const std::vector<AlgorithmEntry> entries = [] {
    std::vector<AlgorithmEntry> e = {
        {"ia2c", "independent advantage actor-critic, n-step targets, local critics (EPyMARL)", false,
         a2c_params(0.001, 0.01),
         [](const TrainingSetup& s) { return on_policy_training(make_a2c(without_value_norm(s.learner), false), s); }},
        {"ippo", "independent PPO: clipped surrogate, GAE, critics on local observations", false, ppo_params(25),
         [](const TrainingSetup& s) { return on_policy_training(make_ppo(with_value_norm(s.learner), false), s); }},
        {"maa2c", "advantage actor-critic with a centralised critic on the global state (EPyMARL)", true,
         a2c_params(0.01, 200),
         [](const TrainingSetup& s) { return on_policy_training(make_a2c(without_value_norm(s.learner), true), s); }},
        {"mappo", "multi-agent PPO: clipped surrogate, GAE, centralised critic on the global state", true,
         ppo_params(25),
         [](const TrainingSetup& s) { return on_policy_training(make_ppo(with_value_norm(s.learner), true), s); }},
    };
    for (auto& n : networked_algorithms()) e.push_back(std::move(n));
    std::sort(e.begin(), e.end(), [](const AlgorithmEntry& a, const AlgorithmEntry& b) { return a.name < b.name; });
    return e;
  }();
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

const PolicyLoader& find_policy_loader(const nlohmann::json& model, const std::string& where) {
  // The on-policy family reads any model entry, so it is asked last.
  static const std::vector<PolicyLoader> loaders = {networked_policy_loader(), on_policy_loader()};
  for (const auto& l : loaders) {
    if (l.accepts(model)) return l;
  }
  throw InputError(where + ": no algorithm family reads this model entry");
}

}  // namespace covey::algos
