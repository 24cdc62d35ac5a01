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
#include <torch/torch.h>

#include "covey/core/random.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"
#include "covey/train/acting.h"

namespace covey::eval {

// A learned policy that carries its own per-env state between steps (the networked agents'
// LSTMs, fingerprints and channels): evaluate() calls start() once, act() before every step and
// stepped() after it.
class StatefulPolicy {
 public:
  virtual ~StatefulPolicy() = default;
  // Fresh state for `envs` envs; env k's episode number is env.episode_number(k) (its channels
  // are seeded from it, so an episode does not depend on how many envs run).
  virtual void start(const VectorEnv& env, uint64_t seed) = 0;
  // Writes group g's actions for the coming step: the mode, or (stochastic) a draw from env k's
  // generator rngs[k].
  virtual void act(VectorEnv& env, int group, bool stochastic, std::vector<FastRandom>& rngs) = 0;
  // After env.step(): the state follows, restarting where an episode ended.
  virtual void stepped(const VectorEnv& env) = 0;
  // Figures the policy keeps per episode (none by default), reported beside the env's metrics:
  // their names, and env k's values for the episode that has just ended (called after env.step(),
  // before stepped()).
  virtual std::vector<MetricDef> episode_metric_specs() const { return {}; }
  virtual void episode_metrics(int64_t /*env*/, double* /*out*/) const {}
};

// How one spec group acts: its model, its stateful policy, or a fixed policy when both are empty.
struct GroupActor {
  nn::GroupActorCritic model{nullptr};
  std::shared_ptr<StatefulPolicy> stateful;
  train::FixedPolicy fixed = train::FixedPolicy::kRandom;
};

// Writes group g's actions drawn from probs [B, A, n] (any device), env k drawing from rngs[k]
// (never an action of probability 0).
void write_sampled_actions(VectorEnv& env, int g, const torch::Tensor& probs, std::vector<FastRandom>& rngs);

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
  torch::Device device = torch::kCPU;
};

struct EvalResult {
  int64_t episodes = 0;
  std::vector<std::vector<double>> group_returns;  // [group][episode]
  std::vector<std::vector<double>> metrics;        // [metric][episode]
  // What stateful policies report per episode (StatefulPolicy::episode_metrics), after the env's.
  std::vector<MetricDef> policy_metric_specs;
  std::vector<std::vector<double>> policy_metrics;  // [metric][episode]
  // Discrete groups: how often each action was taken, over every active agent-step of the counted
  // episodes, [group][action] (empty for a Box group).
  std::vector<std::vector<int64_t>> action_counts;
};

EvalResult evaluate(const EnvFactory& factory, const std::vector<GroupActor>& actors, const EvalOptions& options);

extern const char* const kReturnDefinition;

// {"env", "episodes", "seed", "stochastic", ["episode_seeds",] "groups": {g: {return_mean, return_std, return_ci95}},
//  "metrics": {m: {mean, std, ci95}}, "action_histogram": {g: [fraction of each action]} (Discrete
//  groups), "return_definition"}
nlohmann::ordered_json eval_report(const EnvSpec& spec, const EvalResult& result, const EvalOptions& options);

}  // namespace covey::eval
