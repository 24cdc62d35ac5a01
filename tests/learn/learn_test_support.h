// Helpers for the learning tests: train a config given as TOML text into a temporary directory.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/train/trainer.h"

namespace covey::testing {

// A fresh, empty directory under the system's temporary directory (removed at exit of the test
// program only if the test removes it; each call gets a new name).
std::string temp_dir(const std::string& label);

// Parses the TOML text and trains it (quiet) into run_dir, or into a temporary directory that is
// removed afterwards when run_dir is empty. Like `covey train`, it first sets LibTorch's threads
// to the config's train.torch_threads.
train::TrainSummary train_toml(const std::string& toml, const std::vector<std::string>& overrides = {},
                               const std::string& run_dir = "");

std::string read_text(const std::string& path);

// The column `name` of run/metrics.csv, one cell per row ("" where a row has none; nothing when
// the header lacks it).
std::vector<std::string> metrics_column(const std::string& run, const std::string& name);

// The final evaluation's mean return of group "agent" (the toy envs' only group).
double agent_return(const train::TrainSummary& summary);

// The InputError message training the TOML text (with overrides) gives, or "no error".
std::string train_input_error(const std::string& toml, const std::vector<std::string>& overrides);

}  // namespace covey::testing
