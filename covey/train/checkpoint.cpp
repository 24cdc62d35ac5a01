#include "covey/train/checkpoint.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "covey/core/files.h"
#include "covey/core/sha256.h"

namespace fs = std::filesystem;

namespace covey::train {

void prune_checkpoints(const std::string& run_dir, int64_t keep) {
  auto all = list_checkpoints(run_dir);
  for (int64_t i = 0; i + keep < static_cast<int64_t>(all.size()); ++i) fs::remove_all(all[i]);
}

void write_files_manifest(const std::string& dir) {
  nlohmann::json files = nlohmann::json::object();
  for (const char* name : kCheckpointFiles) {
    const FileDigest d = digest_file((fs::path(dir) / name).string());
    files[name] = {{"bytes", d.bytes}, {"sha256", d.sha256}};
  }
  const nlohmann::json manifest = {{"format", 1}, {"files", files}};
  write_file_atomically((fs::path(dir) / kFilesManifestName).string(), manifest.dump(2) + "\n");
}

void commit_checkpoint(const std::string& partial_dir, const std::string& final_dir) {
  std::error_code ec;
  if (fs::exists(final_dir, ec)) fs::remove_all(final_dir);
  fs::rename(partial_dir, final_dir);
}

}  // namespace covey::train
