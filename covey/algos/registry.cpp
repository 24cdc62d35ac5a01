#include <algorithm>
#include <stdexcept>

#include "covey/algos/a2c.h"
#include "covey/algos/coma.h"
#include "covey/algos/maddpg.h"
#include "covey/algos/networked/networked.h"
#include "covey/algos/on_policy.h"
#include "covey/algos/registry.h"
#include "covey/algos/ppo.h"
#include "covey/algos/value_based.h"
#include "covey/core/error.h"

namespace covey::algos {

const std::vector<AlgorithmEntry>& algorithm_registry() {
  static const std::vector<AlgorithmEntry> entries = [] {
    // An on-policy entry: its [algo_params] table, and [model] as on_policy_model_table() gives it.
    auto on_policy = [](const char* name, const char* summary, std::vector<ParamDef> params, bool centralised,
                        std::unique_ptr<OnPolicyLearner> (*make)(const LearnerSetup&, bool)) {
      return AlgorithmEntry{{name, summary, "on-policy", false, std::move(params), on_policy_model_table(centralised).defs(),
                             {}, {}},
                            [make, centralised](const TrainingSetup& s) {
                              return on_policy_training(make(s.learner, centralised), s);
                            }};
    };
    std::vector<AlgorithmEntry> e = {
        on_policy("coma",
                  "COMA: counterfactual policy gradients, a centralised critic scoring each agent's own actions "
                  "with the others' fixed (PyMARL, EPyMARL; Discrete actions)",
                  coma_table().defs(), true, make_coma),
        on_policy("ia2c", "independent advantage actor-critic, n-step targets, local critics (EPyMARL)",
                  a2c_table(false).defs(), false, make_a2c),
        on_policy("ippo", "independent PPO: clipped surrogate, GAE, critics on local observations", ppo_table().defs(),
                  false, make_ppo),
        on_policy("maa2c", "advantage actor-critic with a centralised critic on the global state (EPyMARL)",
                  a2c_table(true).defs(), true, make_a2c),
        on_policy("mappo", "multi-agent PPO: clipped surrogate, GAE, centralised critic on the global state",
                  ppo_table().defs(), true, make_ppo),
    };
    // A value-based entry: its [algo_params] by mixer, [model] the agent Q-network's.
    auto value_based = [](const char* name, const char* summary, Mixer mixer) {
      return AlgorithmEntry{{name, summary, "value-based", false, value_based_table(mixer).defs(),
                             agent_network_table().defs(), {}, {}},
                            [name](const TrainingSetup& s) { return off_policy_training(name, s); }};
    };
    e.push_back(value_based("iql", "independent Q-learning: per-agent DQN on replay, double Q, target networks (EPyMARL)",
                            Mixer::kNone));
    e.push_back(value_based("vdn", "value decomposition: Q_tot = sum of the agents' Q, trained on the team reward (EPyMARL)",
                            Mixer::kVdn));
    e.push_back(value_based("qmix", "QMIX: a monotonic, state-conditioned mixer of the agents' Q (EPyMARL)",
                            Mixer::kQmix));
    // An entry of the MADDPG family: its [algo_params] by variant, [model] the agent network's.
    auto deterministic = [](const char* name, const char* summary, MaddpgVariant variant) {
      return AlgorithmEntry{{name, summary, "actor-critic on replay", true, maddpg_table(variant).defs(),
                             agent_network_table().defs(), {}, {}},
                            [name](const TrainingSetup& s) { return off_policy_training(name, s); }};
    };
    e.push_back(deterministic("maddpg",
                              "MADDPG: deterministic actors, critics on the state and every learning agent's action "
                              "(Box: Gaussian exploration; Discrete: Gumbel-softmax)",
                              MaddpgVariant::kMaddpg));
    e.push_back(deterministic("ddpg", "DDPG per agent: deterministic actors, critics on the agent's own observation and action",
                              MaddpgVariant::kDdpg));
    e.push_back(deterministic("matd3", "MATD3: MADDPG with twin critics, target policy smoothing and delayed actor updates",
                              MaddpgVariant::kMatd3));
    e.push_back(deterministic("masac",
                              "MASAC: MADDPG's critics with soft, stochastic actors, twin critics and a learned "
                              "temperature (tanh-Gaussian on Box, Gumbel-softmax on Discrete)",
                              MaddpgVariant::kMasac));
    e.push_back(deterministic("mad4pg",
                              "MAD4PG: MADDPG with a categorical distributional critic on projected n-step targets (Mava)",
                              MaddpgVariant::kMad4pg));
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
  config::find_algorithm_schema(name);  // the InputError naming the valid ones
  throw std::logic_error("algorithm '" + name + "' has a config schema but no entry");
}

namespace {

const config::AlgorithmSchemaRegistrar registered([] {
  return std::vector<config::AlgorithmSchema>(algorithm_registry().begin(), algorithm_registry().end());
});

}  // namespace

}  // namespace covey::algos
