// EpisodeLog: a run's episodes.csv (train.episode_log = true), one row per training episode, in
// the order they ended (env order within a step):
//   episode     its index in the run, from 0
//   env_steps   the run's env-steps counted when it ended
//   return/<g>  each group's return (covey's: the mean over the group's agents of their sums)
//   team_return_sum  the sum over every agent of its return (the team objective of a study
//               that adds its agents' rewards)
//   <metric>    each env metric's value at its end
// Rows are appended when metrics.csv writes its row (the episodes that row counts), so a
// checkpoint's LoopState::episodes is exactly how many rows it had seen: a resumed run cuts the
// file back to that many (cut_back) and writes the rest again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "covey/env/spec.h"
#include "covey/rl/runner.h"

namespace covey::train {

class EpisodeLog {
 public:
  EpisodeLog(std::string path, const EnvSpec& spec);

  void create() const;  // the file with its header alone
  // Keeps the header and the first `episodes` rows; InputError when the header is not the one
  // this configuration writes or fewer rows are there.
  void cut_back(int64_t episodes) const;
  // Appends `episodes`' records, numbered from `first_index`.
  void append(const rl::EpisodeStats& episodes, int64_t first_index) const;

 private:
  std::string header_line() const;

  std::string path_;
  EnvSpec spec_;
};

}  // namespace covey::train
