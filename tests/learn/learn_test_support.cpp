#include "tests/learn/learn_test_support.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "covey/core/error.h"
#include "covey/train/process_setup.h"

namespace covey::testing {

namespace {

// The test program's process-wide settings, made once before any test as the covey program makes
// them in main: a test that trains without train_toml() still runs on one torch thread.
[[maybe_unused]] const bool kProcessConfigured = [] {
  train::configure_process();
  train::set_torch_threads(1);
  return true;
}();

}  // namespace

std::string temp_dir(const std::string& label) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("covey-test-" + label + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

train::TrainSummary train_toml(const std::string& toml, const std::vector<std::string>& overrides,
                               const std::string& run_dir) {
  train::TrainOptions options;
  options.run_dir = run_dir.empty() ? temp_dir("run") : run_dir;
  const config::RunConfig config = config::parse_run_config(toml, "test.toml", overrides);
  train::set_torch_threads(config.train.get_int("torch_threads"));  // as `covey train` does
  auto summary = train::train(config, options);
  if (run_dir.empty()) std::filesystem::remove_all(options.run_dir);  // the summary holds what tests read
  return summary;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double agent_return(const train::TrainSummary& summary) {
  return summary.final_eval["groups"]["agent"]["return_mean"].get<double>();
}

std::vector<std::string> metrics_column(const std::string& run, const std::string& name) {
  std::stringstream in(read_text(run + "/metrics.csv"));
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
  const auto at = std::find(header.begin(), header.end(), name);
  if (at == header.end()) return {};
  std::vector<std::string> values;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
    const auto c = static_cast<size_t>(at - header.begin());
    values.push_back(c < cells.size() ? cells[c] : "");
  }
  return values;
}

std::string train_input_error(const std::string& toml, const std::vector<std::string>& overrides) {
  try {
    train_toml(toml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace covey::testing
