// Checkpoints on disk, the reading side: where a run keeps them and how a policy's files are read.
// (Writing them is the trainer's: covey/train/checkpoint.h.)
//
// A run directory keeps its checkpoints in checkpoints/<env steps, 12 digits>/, each holding
//   learner.pt   torch archive: every learner tensor (models, optimisers, normalisers, target
//                critics) and torch's CPU generator state ("torch_rng")
//   state.json   the trainer's counters and the runner's state (envs, partial returns, RNGs)
//   policy.json  what a Policy needs to act without the trainer: the env, each group's policy
//                and model options
//   files.json   the three files' sizes and SHA-256 digests, written last: verify_checkpoint()
//                checks them before LibTorch or the JSON parser reads a byte
// checkpoints/best/ (same files) is the policy a run chose by validation, when it chooses one.
// A checkpoint is written into checkpoints/.<steps>.partial/ and renamed into place when whole,
// so a checkpoint directory with a numeric name is always complete.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

namespace covey::policy {

std::string checkpoint_name(int64_t env_steps);
// A run's checkpoints/ directory, where every checkpoint of the run lives.
std::string checkpoints_dir(const std::string& run_dir);
// Complete checkpoints of a run, oldest first (full paths); none -> empty.
std::vector<std::string> list_checkpoints(const std::string& run_dir);
// A run directory (its newest checkpoint) or a checkpoint directory -> the checkpoint directory;
// InputError when there is none.
std::string resolve_checkpoint(const std::string& path);
// The policy a path names: a checkpoint directory itself, or a run's checkpoints/best/ (written by
// train.select_policy = "best_validation"), or else its newest checkpoint.
std::string resolve_policy_checkpoint(const std::string& path);
// A run's checkpoints/best/ (whether or not it exists).
std::string best_checkpoint_dir(const std::string& run_dir);
inline constexpr const char* kBestCheckpointName = "best";

inline constexpr const char* kFilesManifestName = "files.json";
// The files a checkpoint holds besides files.json, each listed there.
inline constexpr const char* kCheckpointFiles[] = {"learner.pt", "state.json", "policy.json"};
// The same, as the file manifest's writer and reader take them.
const std::vector<std::string>& checkpoint_file_names();

// InputError naming the checkpoint's file and what is wrong with it (missing, truncated, altered)
// when its files are not those files.json records, or when files.json is unreadable. A checkpoint
// an earlier covey wrote has no files.json: it passes unverified, with one warning on stderr per
// process, and false is returned.
bool verify_checkpoint(const std::string& dir);
// verify_checkpoint(checkpoint), where `checkpoint` is the one `path` resolved to; when it is
// corrupt and `path` is a run directory, the error also names the run's newest intact checkpoint.
void verify_resolved_checkpoint(const std::string& path, const std::string& checkpoint);
// The run's newest checkpoint other than `except` that verifies, or "" when there is none.
std::string newest_intact_checkpoint(const std::string& run_dir, const std::string& except);

// Reads with errors naming the file (InputError): a truncated or corrupt file is bad input.
void read_archive(const std::string& file, torch::serialize::InputArchive& archive);
nlohmann::json read_json(const std::string& file);

}  // namespace covey::policy
