// The training loop: collect, update, log, evaluate, checkpoint, for the on-policy family.
//
// train() runs a RunConfig into a run directory:
//   config.toml   the resolved configuration (every key, defaults included)
//   metrics.csv   one row per log interval (columns: docs/metrics.md; the header names them)
//   checkpoints/  every train.checkpoint_every env-steps and at the end (covey/train/checkpoint.h)
//   eval.json     the final greedy evaluation (train.final_eval_episodes episodes)
// With train.select_policy = "best_validation" the evaluations during training run on the held-out
// validation seeds (train.validation_seeds_from), one more follows the last update, and each new
// best of train.select_metric (the mean return, or an env metric) writes checkpoints/best/; eval.json then scores that policy ("selected_by"
// says which and how), eval_last.json the last one, and `covey eval RUN` loads the best.
// Rows, evaluations and checkpoints happen at update boundaries, the first boundary at or past
// each multiple of their interval.
//
// With resume, the run directory's config.toml is read back (overrides may change [train] keys
// only: the budget, logging, evaluation and stopping), the newest checkpoint restores the learner,
// the envs, every RNG and the counters, and metrics.csv is cut back to the rows that checkpoint
// had seen; the run then continues exactly as if it had not stopped (single env thread).
//
// A non-finite loss, statistic or parameter stops training with a TrainingDiverged error naming it
// and the last good checkpoint (no checkpoint is written from the diverged state).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/train/config.h"

namespace covey::train {

class TrainingDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrainOptions {
  std::string run_dir;           // empty: runs/<name>-<UTC time> under runs_root
  std::string runs_root = "runs";
  bool resume = false;           // continue run_dir from its newest checkpoint
  std::ostream* progress = nullptr;  // progress and periodic lines (stderr), or none
  bool progress_is_terminal = false; // redraw one line instead of printing plain lines
};

struct TrainSummary {
  std::string run_dir;
  int64_t env_steps = 0;
  double train_seconds = 0;   // wall time spent outside evaluations
  double eval_seconds = 0;
  std::string stop_reason;    // "budget" | "stop_at_return"
  nlohmann::ordered_json final_eval;  // eval.json's content (null when final_eval_episodes = 0)
};

TrainSummary train(RunConfig config, const TrainOptions& options);

// Reads a run directory's config.toml, applying [train] overrides only (for resume).
RunConfig load_resume_config(const std::string& run_dir, const std::vector<std::string>& overrides);

// Sets LibTorch's intra-op threads (0: one per core) and OpenBLAS's own pool to 1 thread, so the
// two never oversubscribe the machine (OpenBLAS is found with dlsym; absent is fine), and makes
// glibc keep freed memory for reuse instead of returning it to the kernel after every tensor.
void configure_threads(int64_t torch_threads);

}  // namespace covey::train
