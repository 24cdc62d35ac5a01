// train(): the training loop, for every algorithm the registry holds (covey/algos/registry.h).
//
// Each pass collects and updates once (TrainingAlgorithm::iterate()), then, at the update
// boundary at or past each multiple of its interval: evaluates (train.eval_every), writes a
// metrics row (train.log_every, after every evaluation, after the last update) and a checkpoint
// (train.checkpoint_every, and after the last update). It stops when a budget
// (train.total_env_steps, train.total_episodes) is spent or an evaluation reaches
// train.stop_at_return. The parts it
// drives are each in a file of its own: the run directory, the metrics log, the checkpointer, the
// evaluator and policy selector, the progress line and the divergence check.
//
// A run directory gets config.toml, metrics.csv, checkpoints/ and eval.json (covey/train/
// run_directory.h), and with train.episode_log episodes.csv (covey/train/episode_log.h). With train.select_policy = "best_validation", eval.json scores the policy the
// validation chose (covey/train/policy_selector.h) and eval_last.json the last one.
//
// With resume, the newest checkpoint restores the learner, the envs, every RNG and the loop's
// counters, and metrics.csv is cut back to the rows that checkpoint had seen; the run then
// continues exactly as if it had not stopped (single env thread). load_resume_config() reads the
// run's config.toml back.
//
// A non-finite loss, statistic or parameter stops training with TrainingDiverged
// (covey/train/divergence.h). train() seeds torch's generator from the config and changes no
// other process-wide setting: threads and the allocator are the program's (covey/train/
// process_setup.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/profile.h"
#include "covey/config/run_config.h"
#include "covey/train/divergence.h"
#include "covey/train/run_directory.h"

namespace covey::train {

struct TrainOptions {
  std::string run_dir;           // empty: runs/<name>-<UTC time> under runs_root
  std::string runs_root = "runs";
  bool resume = false;           // continue run_dir from its newest checkpoint
  std::ostream* progress = nullptr;  // progress and periodic lines (stderr), or none
  bool progress_is_terminal = false; // redraw one line instead of printing plain lines
  Profile* profile = nullptr;        // where the iterations' time goes (covey bench train), or none
};

enum class StopReason {
  kBudget,        // train.total_env_steps or train.total_episodes reached
  kStopAtReturn,  // an evaluation's team return reached train.stop_at_return
};
const char* stop_reason_name(StopReason reason);  // "budget", "stop_at_return"

struct TrainSummary {
  std::string run_dir;
  int64_t env_steps = 0;
  int64_t gradient_updates = 0;  // optimiser steps on the learning groups' networks
  double train_seconds = 0;   // wall time spent outside evaluations
  double eval_seconds = 0;
  StopReason stop_reason = StopReason::kBudget;
  nlohmann::ordered_json final_eval;  // eval.json's content (null when final_eval_episodes = 0)
};

TrainSummary train(config::RunConfig config, const TrainOptions& options);

}  // namespace covey::train
