// Evaluator: the greedy evaluations a run makes of its learner's current policy.
//
// evaluate() plays `episodes` episodes of a fresh set of the algorithm's actors (one per group,
// scripted groups included) on the eval env, the run's env with [env.eval_params] laid over its
// parameters, and returns the report eval.json holds (covey/eval/evaluate.h). Its wall time is
// added to LoopState::eval_seconds, so the training time excludes it.
// The seeds of episode j: during training, validation_seeds_from + j * validation_seeds_step
// when the config has validation seeds; otherwise, and in the final evaluation,
// eval_seeds_from + j * eval_seeds_step, or derive_seed(eval_seed, j) when eval_seeds_from is -1
// (all of them train.* keys).
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/algos/training_algorithm.h"
#include "covey/env/registry.h"
#include "covey/config/run_config.h"
#include "covey/train/loop_state.h"

namespace covey::train {

class Evaluator {
 public:
  enum class When { kDuringTraining, kFinal };

  // spec: the training env's (the report names its groups and metrics); learning_groups: spec
  // indices, what team_return() averages over.
  Evaluator(const config::RunConfig& config, const EnvSpec& spec, std::vector<int> learning_groups);

  nlohmann::ordered_json evaluate(algos::TrainingAlgorithm& algorithm, int64_t episodes, When when,
                                  LoopState& state) const;

  // The mean over the learning groups of a report's group returns: what train.stop_at_return and
  // the progress line compare.
  double team_return(const nlohmann::ordered_json& report) const;

 private:
  EnvFactory factory_;
  EnvSpec spec_;
  std::vector<int> learning_groups_;
  int64_t validation_from_, validation_step_, eval_from_, eval_step_;
  uint64_t seed_;
  int64_t num_envs_;
  int threads_;
};

}  // namespace covey::train
