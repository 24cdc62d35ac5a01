// Progress: what a person watching a run sees, on the stream it is given (none: nothing).
//
// On a terminal, one line redrawn at most every 250 ms and after the last update: env-steps done
// of the budget, env-steps/s of training since the run started or resumed, the recent training
// return, the last evaluation and the time left at that rate. Elsewhere (a log file), one plain
// line per metrics row instead. The returns shown are team returns, the mean over the learning
// groups.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "covey/rl/runner.h"
#include "covey/train/loop_state.h"

namespace covey::train {

class Progress {
 public:
  Progress(std::ostream* out, bool terminal, std::vector<int> learning_groups);

  // A resumed run: its speed counts from here.
  void resumed(int64_t env_steps, double train_seconds);
  // A metrics row was written: its episodes, its env-steps/s and its evaluation's team return.
  void row(int64_t env_steps, double rate, const rl::EpisodeStats& episodes, std::optional<double> eval_return);
  // After every update; force: draw even within 250 ms of the last line.
  void update(int64_t env_steps, int64_t total, const LoopState& state, bool force);
  void finish();  // ends the redrawn line
  // A line of its own (a stop check's outcome), above the redrawn one.
  void note(const std::string& line);

 private:
  std::ostream* out_;
  bool terminal_;
  std::vector<int> learning_groups_;
  double recent_return_, last_eval_return_;
  double start_steps_ = 0, start_seconds_ = 0;
  std::chrono::steady_clock::time_point last_drawn_{};
};

}  // namespace covey::train
