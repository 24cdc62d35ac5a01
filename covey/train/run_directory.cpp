#include "covey/train/run_directory.h"

#include <filesystem>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/utc_time.h"
#include "covey/train/checkpoint.h"

namespace fs = std::filesystem;

namespace covey::train {

RunDirectory RunDirectory::create(const std::string& dir, const std::string& runs_root, const config::RunConfig& config) {
  std::string path = dir;
  if (path.empty()) {
    const std::string base = (fs::path(runs_root) / (config.name + "-" + utc_now("%Y%m%dT%H%M%SZ"))).string();
    path = base;
    for (int n = 2; fs::exists(path); ++n) path = base + "-" + std::to_string(n);
  } else if (fs::exists(fs::path(path) / "metrics.csv") || !list_checkpoints(path).empty()) {
    throw InputError("--run-dir " + path + " already holds a run (use --resume " + path +
                     " to continue it, or choose another directory)");
  }
  fs::create_directories(checkpoints_dir(path));
  RunDirectory run(path);
  write_file_atomically(run.file("config.toml"), config.to_toml());
  return run;
}

std::string RunDirectory::file(const std::string& name) const { return (fs::path(path_) / name).string(); }

void RunDirectory::write_report(const std::string& name, const nlohmann::ordered_json& report) const {
  write_file_atomically(file(name), report.dump(2) + "\n");
}

config::RunConfig load_resume_config(const std::string& run_dir, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    if (o.rfind("train.", 0) != 0) {
      throw InputError("--set " + o + ": a resumed run may change [train] keys only (train.<key>=value)");
    }
  }
  const std::string path = (fs::path(run_dir) / "config.toml").string();
  if (!fs::is_regular_file(path)) throw InputError("--resume " + run_dir + ": no config.toml (not a run directory)");
  return config::load_resolved_config(path, overrides);
}

}  // namespace covey::train
