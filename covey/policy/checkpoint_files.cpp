#include "covey/policy/checkpoint_files.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iterator>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/file_manifest.h"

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

namespace {

// A checkpoint directory, whole or damaged (a damaged one is named as such when it is read).
bool is_checkpoint_dir(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(path) / "policy.json", ec) ||
         fs::is_regular_file(fs::path(path) / kFilesManifestName, ec);
}

}  // namespace

std::string resolve_checkpoint(const std::string& path) {
  std::error_code ec;
  if (is_checkpoint_dir(path)) return path;
  if (!fs::is_directory(path, ec)) throw InputError("checkpoint " + path + ": no such directory");
  auto all = list_checkpoints(path);
  if (all.empty()) throw InputError(path + " holds no checkpoint (expected a run directory with checkpoints/ or a checkpoint directory)");
  return all.back();
}

std::string best_checkpoint_dir(const std::string& run_dir) {
  return (fs::path(checkpoints_dir(run_dir)) / kBestCheckpointName).string();
}

std::string resolve_policy_checkpoint(const std::string& path) {
  const std::string best = best_checkpoint_dir(path);
  if (is_checkpoint_dir(best)) return best;
  return resolve_checkpoint(path);
}

const std::vector<std::string>& checkpoint_file_names() {
  static const std::vector<std::string> names(std::begin(kCheckpointFiles), std::end(kCheckpointFiles));
  return names;
}

bool verify_checkpoint(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / kFilesManifestName, ec)) {
    static std::atomic<bool> warned{false};
    if (!warned.exchange(true)) {
      std::fprintf(stderr, "warning: checkpoint %s has no %s (an earlier covey wrote it): its files are not verified\n",
                   dir.c_str(), kFilesManifestName);
    }
    return false;
  }
  verify_file_manifest(dir, checkpoint_file_names(), kFilesManifestName, "checkpoint file");
  return true;
}

std::string newest_intact_checkpoint(const std::string& run_dir, const std::string& except) {
  auto all = list_checkpoints(run_dir);
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    if (fs::path(*it) == fs::path(except)) continue;
    try {
      verify_checkpoint(*it);
      return *it;
    } catch (const InputError&) {
    }
  }
  return "";
}

void verify_resolved_checkpoint(const std::string& path, const std::string& checkpoint) {
  try {
    verify_checkpoint(checkpoint);
  } catch (const InputError& e) {
    std::error_code ec;
    if (fs::equivalent(path, checkpoint, ec)) throw;
    const std::string intact = newest_intact_checkpoint(path, checkpoint);
    throw InputError(std::string(e.what()) + "; " +
                     (intact.empty() ? path + " has no intact checkpoint"
                                     : "the newest intact checkpoint of " + path + " is " + intact + " (name it to use it)"));
  }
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
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    throw InputError("checkpoint file " + file + " is corrupt or truncated: " + e.what());
  }
}

}  // namespace covey::policy
