#include "covey/train/checkpoint.h"

#include <filesystem>

#include "covey/core/file_manifest.h"

namespace fs = std::filesystem;

namespace covey::train {

void prune_checkpoints(const std::string& run_dir, int64_t keep) {
  auto all = list_checkpoints(run_dir);
  for (int64_t i = 0; i + keep < static_cast<int64_t>(all.size()); ++i) fs::remove_all(all[i]);
}

void write_files_manifest(const std::string& dir) {
  write_file_manifest(dir, policy::checkpoint_file_names(), kFilesManifestName);
}

void commit_checkpoint(const std::string& partial_dir, const std::string& final_dir) {
  std::error_code ec;
  if (fs::exists(final_dir, ec)) fs::remove_all(final_dir);
  fs::rename(partial_dir, final_dir);
}

}  // namespace covey::train
