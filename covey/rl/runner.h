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
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"
#include "covey/rl/rollout.h"
#include "covey/rl/training_envs.h"

namespace covey::rl {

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
