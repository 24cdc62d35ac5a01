// Finished runs read back from their directories, for the commands that compare them (covey
// compare, covey report).
//
// read_run_record() reads a run directory's resolved config.toml. group_by_config() groups runs by
// configuration: two runs share one when their config.toml files agree on every key but `seed`
// and `name`. A configuration is labelled by its `name`, numbered ("name #2") where two share one,
// and `differs` lists its "section.key = value" lines that not every configuration has.
// require_one_env() refuses runs of different envs. read_final_eval() reads a run's eval.json,
// each group's return_mean and each metric's mean checked to be numbers (nullopt when the run has
// none yet). read_metrics_csv() reads metrics.csv (covey/train/metrics_log.h): one row per log
// interval, an empty cell read as NaN; read_run_csv() any table of numbers a run writes whose
// first column increases (episodes.csv: "episode").
// Each is an InputError naming the file and the problem on bad input.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/config/run_config.h"

namespace covey::train {

struct RunRecord {
  std::string dir;
  config::RunConfig config;
};
RunRecord read_run_record(const std::string& dir);

struct ConfigGroup {
  std::string label;
  std::vector<size_t> runs;            // indices into the runs given
  std::vector<std::string> lines;      // the configuration's "section.key = value" lines
  std::vector<std::string> differs;    // those of its lines not every configuration has
};
std::vector<ConfigGroup> group_by_config(const std::vector<RunRecord>& runs);
void require_one_env(const std::vector<RunRecord>& runs);
std::optional<nlohmann::json> read_final_eval(const std::string& dir);

struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // NaN where a cell is empty
  // The column's index, or -1.
  int column(const std::string& name) const;
};
MetricsTable read_metrics_csv(const std::string& path);
MetricsTable read_run_csv(const std::string& path, const std::string& first_column);

}  // namespace covey::train
