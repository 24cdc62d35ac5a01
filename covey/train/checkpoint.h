// Checkpoints on disk, the writing side; the layout and the reading side are the policy layer's
// (covey/policy/checkpoint_files.h), named here too for the trainer's code.
#pragma once

#include <cstdint>
#include <string>

#include "covey/policy/checkpoint_files.h"

namespace covey::train {

using policy::best_checkpoint_dir;
using policy::kCheckpointFiles;
using policy::kFilesManifestName;
using policy::checkpoint_name;
using policy::checkpoints_dir;
using policy::kBestCheckpointName;
using policy::list_checkpoints;
using policy::read_archive;
using policy::read_json;
using policy::resolve_checkpoint;
using policy::resolve_policy_checkpoint;
using policy::verify_checkpoint;

// Deletes all but the newest `keep`.
void prune_checkpoints(const std::string& run_dir, int64_t keep);
// Writes dir/files.json (atomically) from the sizes and SHA-256 digests of dir's checkpoint files.
void write_files_manifest(const std::string& dir);
// Renames a finished partial directory into place as checkpoints/<name>, replacing an old one.
void commit_checkpoint(const std::string& partial_dir, const std::string& final_dir);

}  // namespace covey::train
