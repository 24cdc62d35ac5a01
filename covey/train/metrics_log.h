// MetricsLog: a run's metrics.csv, one row per log interval (docs/metrics.md lists the columns).
//
// The columns follow from the env's spec and the algorithm's statistics: the counters and timings,
// the mean return of every group and the mean of every env metric over the training episodes that
// ended in the interval, the mean of every statistic over the interval's updates, and the returns
// and metrics of the evaluation that ran at that row. A cell is empty where the interval has
// nothing to report. The interval lives in LoopState, so a checkpoint carries it.
// Rows are appended and flushed one at a time. A resumed run cuts the file back to the rows its
// checkpoint had seen (cut_back), and writes the rest again.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/spec.h"
#include "covey/rl/runner.h"
#include "covey/train/loop_state.h"

namespace covey::train {

// How metrics.csv writes a number: 10 significant digits; "nan", "inf" and "-inf" for the
// others. The progress lines and the divergence message write numbers the same way.
std::string metric_number(double v);

class MetricsLog {
 public:
  MetricsLog(std::string path, const EnvSpec& spec, std::vector<std::string> stat_names);

  void create() const;  // the file with its header alone
  // Keeps the header and the rows up to env_steps; InputError when the header is not the one this
  // configuration writes.
  void cut_back(int64_t env_steps) const;

  // One update's statistics, into the interval.
  void add_update(const std::map<std::string, double>& stats, LoopState& state) const;
  // Writes the interval's row (eval: the evaluation that ran at it, or null), counts its episodes
  // into state.episodes and starts the next interval. Returns the interval's env-steps per second
  // of training.
  double write_row(int64_t env_steps, const rl::EpisodeStats& episodes, const nlohmann::ordered_json* eval,
                   LoopState& state) const;

 private:
  std::string header_line() const;

  std::string path_;
  EnvSpec spec_;
  std::vector<std::string> stat_names_;
  std::vector<std::string> columns_;
};

}  // namespace covey::train
