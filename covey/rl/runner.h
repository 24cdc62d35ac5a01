// OnPolicyRunner: collects rollouts from a VectorEnv with the learners' models and the scripted
// policies of the groups that do not learn, and keeps the episode statistics.
//
// collect() steps the envs rollout.steps() times. Per step, each learning group acts with ONE
// forward of its actor over every env and agent (under InferenceMode, results copied into the
// preallocated rollout), each other group acts with its ScriptedPolicy, then the envs step.
//
// Episode statistics follow covey's return definition: an agent's return is the sum of its
// rewards over the episode; a group's return is the mean over its agents. Completed episodes
// accumulate until take_episode_stats().
//
// Recurrent models carry their hidden states from step to step (and from one collect() to the
// next), zeroed wherever an episode starts.
//
// save_state()/load_state() cover everything that decides what the next collect() does besides
// the models: the envs, the partial episode returns, the hidden states, the scripted policies'
// random generator and the step counter.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/core/profile.h"
#include "covey/core/random.h"
#include "covey/env/scripted_policy.h"
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"
#include "covey/policy/acting.h"
#include "covey/rl/rollout.h"

namespace covey::rl {

struct GroupControl {
  bool learns = true;
  std::shared_ptr<const ScriptedPolicy> scripted;  // when it does not learn
};

struct EpisodeStats {
  int64_t episodes = 0;
  std::vector<double> return_sum;  // per spec group
  std::vector<double> metric_sum;  // per spec metric
  // Each episode on its own, in the order they ended (env order within a step), record_size()
  // numbers each: the env-steps counted when it ended, each group's return, each metric.
  std::vector<double> records;
  static int64_t record_size(const EnvSpec& spec) {
    return 1 + static_cast<int64_t>(spec.groups.size()) + spec.num_metrics();
  }
};

// The episodes a training loop completes, in covey's return definition: add_step() after every
// env.step() adds the step's rewards and counts each episode that ended (its group returns and
// final metrics, summed and one by one); take() hands the completed ones over and starts counting
// afresh; pending() is how many it would hand over now.
// save_json()/load_json() cover the partial returns and the completed episodes not yet taken,
// so a resumed run's next log row counts the same episodes.
class EpisodeTally {
 public:
  explicit EpisodeTally(const VectorEnv& env);
  // env_steps: the run's env-steps counted with this step (what an episode's record holds).
  void add_step(const VectorEnv& env, int64_t env_steps);
  EpisodeStats take();
  int64_t pending() const { return stats_.episodes; }
  void save_json(nlohmann::json& out) const;  // adds partial_returns and pending_* to `out`
  void load_json(const nlohmann::json& state, const std::string& where);  // InputError naming the field

 private:
  policy::EpisodeReturns returns_;
  EpisodeStats stats_;
};

// The envs a training run steps, with what every family's collection shares: the groups that do
// not learn (acting with their ScriptedPolicy from one generator), the env-step counter and the
// episode tally. save_json()/load_json() cover all of it (keys env, env_steps, fixed_rng and the
// tally's), so a resumed run steps on exactly.
class TrainingEnvs {
 public:
  TrainingEnvs(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed,
               std::vector<GroupControl> control);
  VectorEnv& env() { return env_; }
  const VectorEnv& env() const { return env_; }
  const std::vector<GroupControl>& control() const { return control_; }
  int64_t env_steps() const { return env_steps_; }

  void act_scripted(int group);  // a group that does not learn writes its actions
  void step();                   // every env steps; counts the env-steps and the episodes that ended
  EpisodeStats take_episode_stats() { return tally_.take(); }
  int64_t pending_episodes() const { return tally_.pending(); }

  void save_json(nlohmann::json& out) const;
  void load_json(const nlohmann::json& state, const std::string& where);  // InputError naming the field

 private:
  VectorEnv env_;
  std::vector<GroupControl> control_;
  FastRandom fixed_rng_;
  int64_t env_steps_ = 0;
  EpisodeTally tally_;
};

class OnPolicyRunner {
 public:
  OnPolicyRunner(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed,
                 std::vector<GroupControl> control, torch::Device device);

  VectorEnv& env() { return envs_.env(); }
  int64_t env_steps() const { return envs_.env_steps(); }  // env-steps stepped so far (B per step)

  // models: one per learning group in spec order; rollouts likewise.
  void collect(std::vector<nn::GroupActorCritic>& models, std::vector<GroupRollout>& rollouts);
  EpisodeStats take_episode_stats();
  int64_t pending_episodes() const { return envs_.pending_episodes(); }
  // collect()'s parts ("collect: acting", "collect: env step", "collect: storing") into it.
  void profile_into(Profile* profile) { profile_ = profile; }

  nlohmann::json save_state() const;
  void load_state(const nlohmann::json& state);

 private:
  void ensure_hidden(size_t learner, const nn::GroupActorCritic& model);
  nlohmann::json hidden_json() const;
  void load_hidden(const nlohmann::json& hidden, const std::string& where);

  TrainingEnvs envs_;
  VectorEnv& env_;  // envs_.env()
  torch::Device device_;
  // Recurrent learning groups: the hidden states the next step starts from, [B, A, hidden]
  // (undefined for MLP models), per learning group in spec order.
  std::vector<torch::Tensor> actor_h_, critic_h_;
  Profile* profile_ = nullptr;
};

}  // namespace covey::rl
