#include "covey/policy/checkpoint_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "covey/core/error.h"
#include "covey/core/files.h"

namespace fs = std::filesystem;

namespace covey::policy {

std::string checkpoint_name(int64_t env_steps) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%012lld", static_cast<long long>(env_steps));
  return buffer;
}

std::string checkpoints_dir(const std::string& run_dir) { return (fs::path(run_dir) / "checkpoints").string(); }

std::vector<std::string> list_checkpoints(const std::string& run_dir) {
  std::vector<std::string> out;
  const fs::path dir = checkpoints_dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty()) continue;
    if (!std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string resolve_checkpoint(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(fs::path(path) / "policy.json", ec)) return path;
  if (!fs::is_directory(path, ec)) throw InputError("checkpoint " + path + ": no such directory");
  auto all = list_checkpoints(path);
  if (all.empty()) throw InputError(path + " holds no checkpoint (expected a run directory with checkpoints/ or a checkpoint directory)");
  return all.back();
}

std::string best_checkpoint_dir(const std::string& run_dir) {
  return (fs::path(checkpoints_dir(run_dir)) / kBestCheckpointName).string();
}

std::string resolve_policy_checkpoint(const std::string& path) {
  std::error_code ec;
  const std::string best = best_checkpoint_dir(path);
  if (fs::is_regular_file(fs::path(best) / "policy.json", ec)) return best;
  return resolve_checkpoint(path);
}

void read_archive(const std::string& file, torch::serialize::InputArchive& archive) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError("checkpoint file " + file + " is missing");
  try {
    archive.load_from(file);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint file " + file + " is corrupt or truncated: " + e.what_without_backtrace());
  }
}

nlohmann::json read_json(const std::string& file) {
  const std::string text = read_file(file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("checkpoint file " + file + " is corrupt or truncated: " + e.what());
  }
}

}  // namespace covey::policy
