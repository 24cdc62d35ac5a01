// The exported policy file (`covey export RUN_DIR --out team.covey`): one file that holds what a
// Policy needs to act, and nothing of the training (no optimiser state, replay or critic).
//
// Layout, byte for byte:
//   "covey-policy <format version>\n"       the magic line; this covey writes and reads version 1
//   <manifest>\n                             one line of JSON: format_version, covey_version,
//                                            created (UTC), source (the checkpoint it came from),
//                                            env, env_steps, groups, policy_bytes, model_bytes, and
//                                            crc32 (hex) of the payload
//   <payload>                                policy.json (policy_bytes) then the networks' torch
//                                            archive (model_bytes: "model/<group>" per learned group)
// read_policy_file() checks the magic line, refuses a newer format version with a message saying
// so, checks the sizes and the CRC-32, and gives back policy.json and the archive's bytes; any
// problem is an InputError naming the file. write_policy_file() writes through a temporary file
// renamed into place, so a reader never sees half of one.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace covey::policy {

inline constexpr int kPolicyFileVersion = 1;

struct PolicyFileContents {
  nlohmann::json manifest;  // the manifest line
  nlohmann::json policy;    // policy.json
  std::string networks;     // the torch archive's bytes
};

PolicyFileContents read_policy_file(const std::string& file);
// The same from the file's bytes; `where` names it in errors ("policy file team.covey").
PolicyFileContents parse_policy_file(std::string_view bytes, const std::string& where);
// `source` is the checkpoint the policy came from (recorded in the manifest).
void write_policy_file(const std::string& file, const nlohmann::json& policy, const std::string& networks,
                       const std::string& source);
// Whether `path` is a regular file that starts with the magic line's first word (whatever its
// version): Policy::load then reads it as a policy file rather than a checkpoint directory.
bool looks_like_policy_file(const std::string& path);

}  // namespace covey::policy
