// PolicyManifest: a checkpoint's policy.json (and a policy file's copy of it) as covey reads it
// before any network: the env and its parameters, the env-steps trained, each group with the
// policy that acts for it ("learn" or a scripted policy's name) and, when it learned, its model
// entry, and the BLAS kernels it was trained with (train.blas_kernels, covey/train/process_setup.h;
// absent: "openblas"). Without LibTorch, so that the checkpoint harness (fuzz/) parses it as covey does.
//
// parse_policy_manifest() validates the structure and every learned group's model entry (a
// networked team's, covey/policy/networked_options.h, or an actor-critic's,
// covey/nn/model_options.h), throwing InputError naming the field after `where`. The env's name,
// its parameters and the scripted policies' names are checked later, against the registry, when
// the Policy builds the env (covey/policy/policy.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace covey::policy {

struct PolicyManifest {
  struct Group {
    std::string name;
    std::string policy;     // "learn" or a scripted policy
    nlohmann::json model;   // "learn": the model entry (validated); otherwise null
  };
  std::string env;
  int64_t env_steps = 0;
  std::map<std::string, std::string> env_params;
  std::vector<Group> groups;
  std::string blas_kernels = "openblas";  // or "avx512"
};

PolicyManifest parse_policy_manifest(const nlohmann::json& manifest, const std::string& where);

}  // namespace covey::policy
