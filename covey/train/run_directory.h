// RunDirectory: where a run's files live, and how a new run's directory is made.
//
//   config.toml     the resolved configuration (every key, defaults included)
//   metrics.csv     one row per log interval (covey/train/metrics_log.h)
//   checkpoints/    covey/train/checkpoint.h
//   eval.json       the final evaluation; eval_last.json that of the last policy when one was
//                   selected (covey/train/policy_selector.h)
//
// create() makes a new run's directory: the one given, which must not hold a run already (resume
// it instead), or <runs_root>/<name>-<UTC time>, with -2, -3, ... appended while that exists; it
// writes config.toml there. open() names an existing run's directory, for resuming it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/config/run_config.h"

namespace covey::train {

class RunDirectory {
 public:
  static RunDirectory create(const std::string& dir, const std::string& runs_root, const config::RunConfig& config);
  static RunDirectory open(const std::string& dir) { return RunDirectory(dir); }

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const;  // path()/name
  // Writes path()/name atomically, as the indented JSON of the report.
  void write_report(const std::string& name, const nlohmann::ordered_json& report) const;

 private:
  explicit RunDirectory(std::string path) : path_(std::move(path)) {}
  std::string path_;
};

// Reads a run directory's config.toml for resuming it, applying overrides of [train] keys only
// (the budget, logging, evaluation and stopping); other keys are InputErrors. One an earlier
// covey wrote resumes with its renamed keys mapped and one warning on stderr (load_resolved_config).
config::RunConfig load_resume_config(const std::string& run_dir, const std::vector<std::string>& overrides);

}  // namespace covey::train
