// The off-policy family (IQL, VDN, QMIX; the MADDPG family) as the trainer sees it.
//
// off_policy_training() (covey/algos/training_algorithm.h, off_policy_training.cpp) owns the envs
// and the loop of one iterate(): each learning group explores (OffPolicyLearner::explore writes its
// actions into the envs), the scripted groups act, the envs step, the transition is stored; then,
// once the buffer holds learning_starts transitions, the learner makes updates_per_step gradient
// updates per vector step (a fraction accumulates: 0.25 is one update every fourth vector step).
// Budgets are therefore explicit: a run of E env-steps over B envs makes about E / B *
// updates_per_step updates.
//
// A team has one learner per family that it learns with: the value-based groups share one (one
// mixer spans them), the MADDPG family's groups another. Each learner has its own
// rl::TransitionReplay and its own schedule: the value-based one stores its groups (its team
// reward is theirs), the MADDPG family's stores every learning group, since its centralised
// critics read every learning agent's action (a value-based group's next action is its target
// policy's, target_actions()).
//
// Checkpoints hold the networks, the optimisers, the target networks and, with
// checkpoint_replay (the default), every stored transition, so a resumed run continues exactly;
// with checkpoint_replay = false the buffer starts empty after a resume (smaller checkpoints, an
// inexact resume that waits for learning_starts transitions again).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "covey/algos/on_policy.h"
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"
#include "covey/rl/replay.h"

namespace covey::algos {

// How an off-policy learner uses its replay: read by OffPolicyTraining.
struct ReplaySchedule {
  int64_t buffer_size = 0;      // transitions
  int64_t batch_size = 0;       // transitions per gradient update
  int64_t learning_starts = 0;  // transitions stored before the first update
  double updates_per_step = 1;  // gradient updates per vector step of all envs
  bool checkpoint_replay = true;
};

// A learner's batch, as its hyperparameters ask: batch_size transitions with n_step returns
// discounted by gamma, a time limit valued by time_limit_bootstrap.
template <class Params>
rl::ReplayBatch sample_batch(const rl::TransitionReplay& replay, const Params& p) {
  return replay.sample(p.batch_size, p.n_step, p.gamma, rl::TransitionReplay::truncation(p.time_limit_bootstrap));
}

class OffPolicyLearner {
 public:
  virtual ~OffPolicyLearner() = default;
  virtual const ReplaySchedule& schedule() const = 0;
  virtual std::vector<std::string> stat_names() const = 0;  // per learning group: "<stat>/<group>"
  // Writes every learning group's exploratory actions for the coming step into env (env_steps:
  // the run's env-steps so far, for the exploration schedule) and returns them, one tensor per
  // learning group as TransitionReplay::end_step takes them.
  virtual std::vector<torch::Tensor> explore(VectorEnv& env, int64_t env_steps) = 0;
  // One gradient update from the replay; its statistics as stat_names() names them.
  virtual std::map<std::string, double> update(const rl::TransitionReplay& replay) = 0;

  // The networks that act (one per learning group it trains, spec order): evaluation, policy.json,
  // checkpoints.
  virtual size_t num_models() const = 0;
  virtual nn::GroupActorCritic& model(size_t i) = 0;

  // What the target policy of model i's group does at observations obs [N, A, obs] (mask: its
  // legal actions [N, A, n], or undefined): int64 [N, A] on Discrete, float [N, A, d] on Box.
  // Another learner of a mixed team reads it: a MADDPG critic's target needs every learning
  // group's next action, a value-based group's included.
  virtual torch::Tensor target_actions(size_t i, const torch::Tensor& obs, const torch::Tensor& mask) = 0;

  // Every tensor the learner owns (networks, targets, optimisers, counters).
  virtual void save(torch::serialize::OutputArchive& archive) = 0;
  virtual void load(torch::serialize::InputArchive& archive) = 0;
};

}  // namespace covey::algos
