// Evaluation: N episodes of a set of group policies, run in parallel, independent of how many.
//
// Episode j (0 <= j < N) starts from derive_seed(seed, j) (VectorEnv's per-episode seeding), or
// from episode_seeds[j] when a seed list is given, and,
// with stochastic actions, samples from its own generator seeded from (seed, j): so every episode
// is the same whatever num_envs is, and two runs evaluated with one seed face the same episodes.
// Training seeds envs from (seed, env, episode) through another derivation, so the evaluation
// episodes are disjoint from the training ones.
//
// Greedy actions are the distribution's mode (argmax, or the Gaussian mean).
// Return definition (everywhere in covey): an agent's return is the sum of its rewards over the
// episode; a group's return is the mean over its agents.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/random.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/policy/actor.h"

namespace covey::eval {

// Watches an evaluation step by step (covey render records its episodes through one). Called with
// every env of the batch, including episodes past the last counted one.
class EvalObserver {
 public:
  virtual ~EvalObserver() = default;
  // The actors have written the step's actions into env's action buffers; nothing has stepped.
  virtual void before_step(const VectorEnv& env) = 0;
  // env has stepped (and auto-reset the envs whose episode ended); the actions are still in its
  // buffers, clipped where they were out of bounds.
  virtual void after_step(const VectorEnv& env) = 0;
};

struct EvalOptions {
  int64_t episodes = 1000;
  uint64_t seed = 0;
  bool stochastic = false;
  int64_t num_envs = 200;
  // When set: episode j resets with episode_seeds[j] itself (episodes must equal its size), as a
  // reference's evaluation does with its seed list (CACC's 2000, 2010, ..., 2490 with
  // reference_seeding=true).
  std::vector<uint64_t> episode_seeds;
  int threads = 1;
  EvalObserver* observer = nullptr;  // not owned; null: none
};

struct EvalResult {
  int64_t episodes = 0;
  std::vector<std::vector<double>> group_returns;  // [group][episode]
  std::vector<std::vector<double>> metrics;        // [metric][episode]
  // What the actors report per episode (policy::Actor::episode_metrics), after the env's.
  std::vector<MetricDef> policy_metric_specs;
  std::vector<std::vector<double>> policy_metrics;  // [metric][episode]
  // Discrete groups: how often each action was taken, over every active agent-step of the counted
  // episodes, [group][action] (empty for a Box group).
  std::vector<std::vector<int64_t>> action_counts;
};

// actors: one per spec group, in spec order (each is start()ed, so give each evaluation its own).
EvalResult evaluate(const EnvFactory& factory, const std::vector<std::shared_ptr<policy::Actor>>& actors,
                    const EvalOptions& options);

extern const char* const kReturnDefinition;

// {"env", "episodes", "seed", "stochastic", ["episode_seeds",] "groups": {g: {return_mean, return_std, return_ci95}},
//  "metrics": {m: {mean, std, ci95}}, "action_histogram": {g: [fraction of each action]} (Discrete
//  groups), "return_definition"}
nlohmann::ordered_json eval_report(const EnvSpec& spec, const EvalResult& result, const EvalOptions& options);

}  // namespace covey::eval
