// TrainingAlgorithm: what the training loop (covey/train/trainer.h) drives. An algorithm owns its
// envs' runner, its buffers and its networks; the loop owns budget, logging, evaluation,
// checkpoints and stopping. Three families implement it: the on-policy actor-critics
// (covey/algos/on_policy.h, collected by OnPolicyRunner), the off-policy learners on replay
// (covey/algos/off_policy.h) and the networked agents (covey/algos/networked/networked.h), whose
// acting carries LSTM states, fingerprints and channels of their own.
//
// iterate() collects (one rollout, or one vector step into the replay) and updates as the family
// does, returning the statistics named by stat_names() (none from an iteration that made no
// update). actors() says how each spec group acts in an evaluation (scripted groups included),
// one fresh policy::Actor per group.
// save()/load() write every tensor (networks, optimisers, acting state) into the torch archive;
// save_state()/load_state() the JSON the runner keeps (envs, partial returns, counters).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/core/profile.h"
#include "covey/algos/off_policy.h"
#include "covey/algos/on_policy.h"
#include "covey/env/registry.h"
#include "covey/policy/actor.h"
#include "covey/rl/runner.h"

namespace covey::algos {

struct TrainingSetup {
  const EnvFactory* factory = nullptr;
  LearnerSetup learner;              // spec, learning groups, model options, algorithm params
  std::vector<rl::GroupControl> control;  // per spec group
  uint64_t seed = 0;
  int threads = 1;
};

class TrainingAlgorithm {
 public:
  virtual ~TrainingAlgorithm() = default;
  virtual int64_t env_steps() const = 0;
  // Gradient updates made so far: optimiser steps on the learning groups' networks (a PPO
  // iteration makes epochs x minibatches, an A2C one 1, an off-policy learner one per update()).
  virtual int64_t gradient_updates() const = 0;
  virtual std::map<std::string, double> iterate() = 0;
  virtual std::vector<std::string> stat_names() const = 0;
  virtual rl::EpisodeStats take_episode_stats() = 0;
  // Training episodes finished since the last take_episode_stats().
  virtual int64_t pending_episodes() const = 0;
  virtual std::vector<std::shared_ptr<policy::Actor>> actors() = 0;
  // The name of the first parameter that is not finite, or "" when all are.
  virtual std::string non_finite_parameter() = 0;
  // policy.json's "model" entry for the i-th learning group.
  virtual nlohmann::json model_json(size_t i) = 0;
  virtual void save(torch::serialize::OutputArchive& archive) = 0;
  virtual void load(torch::serialize::InputArchive& archive) = 0;
  virtual nlohmann::json save_state() const = 0;
  virtual void load_state(const nlohmann::json& state) = 0;
  // Where iterate()'s time goes, into `profile` (null: stop measuring); a family without
  // measured parts leaves it empty.
  virtual void profile_into(Profile* /*profile*/) {}
};

// What the families whose learning groups act by one GroupActorCritic each share. group_actors():
// how each spec group acts in an evaluation (the learning groups by their models, in spec order;
// the others by their scripted policy). first_non_finite_parameter(): the first parameter of those
// models that is not finite, named with its group ("" when all are).
std::vector<std::shared_ptr<policy::Actor>> group_actors(const std::vector<rl::GroupControl>& control,
                                                     const std::vector<nn::GroupActorCritic>& models,
                                                     torch::Device device);
std::string first_non_finite_parameter(const std::vector<nn::GroupActorCritic>& models, const EnvSpec& spec,
                                       const std::vector<int>& learning_groups);

// The on-policy family: an OnPolicyLearner fed by an OnPolicyRunner.
std::unique_ptr<TrainingAlgorithm> on_policy_training(std::unique_ptr<OnPolicyLearner> learner,
                                                      const TrainingSetup& setup);
// The off-policy family: an OffPolicyLearner per family the team learns with (the value-based
// groups', the MADDPG family's), each fed from its TransitionReplay. algo: the run's algorithm,
// for the learning groups setup.learner.group_algos does not name.
std::unique_ptr<TrainingAlgorithm> off_policy_training(const std::string& algo, const TrainingSetup& setup);

}  // namespace covey::algos
