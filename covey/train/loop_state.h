// LoopState: what the training loop counts, which is what a checkpoint carries of the loop besides
// the learner and the runner (state.json's "counters"), so that a resumed run continues exactly.
//
// The loop and its parts each advance their own fields: the loop the budget counters and the
// boundaries of the log, evaluation and checkpoint intervals, the metrics log the interval it is
// accumulating, the evaluator the evaluation time, the policy selector the best score so far.
// to_json() writes the object checkpoints have always held; from_json() validates one, naming
// `where` in its errors, and reads checkpoints written before policy selection existed.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace covey::train {

struct LoopState {
  int64_t updates = 0;
  int64_t episodes = 0;  // training episodes finished, as the metrics rows have counted them
  // The next env-step at or past which a row, an evaluation (-1: never) and a checkpoint are due.
  int64_t next_log = 0, next_eval = 0, next_checkpoint = 0;
  double train_seconds = 0;  // collection and updates
  double eval_seconds = 0;
  // The log interval being accumulated: where it started, and its updates' statistics.
  int64_t interval_start_steps = 0;
  double interval_start_seconds = 0;
  std::map<std::string, double> stat_sums;
  int64_t stat_count = 0;
  bool evaluated = false;  // an evaluation has run (the progress line then shows one)
  // train.select_policy = "best_validation": the best validation score so far and its env-steps
  // (-1: none yet); checkpoints/best/ holds that policy.
  double best_score = 0;
  int64_t best_steps = -1;

  // A new run's: the first boundary of each interval at its first multiple (eval_every 0: never).
  static LoopState starting(int64_t log_every, int64_t eval_every, int64_t checkpoint_every);

  nlohmann::json to_json() const;
  void from_json(const nlohmann::json& j, const std::string& where);
};

// The boundary after `next` once `env_steps` has reached it: intervals fall on multiples of
// `every`, and an update that crosses several of them owes one row (or evaluation, or
// checkpoint), not several.
int64_t next_boundary(int64_t next, int64_t env_steps, int64_t every);

}  // namespace covey::train
