// The JSON around a checkpoint's networks, read as covey reads it before LibTorch sees a byte: the
// first byte picks the reader, the rest is its input.
//   0  state.json's "counters" (covey/train/loop_state.h): an accepted object must save and read
//      back the same
//   1  policy.json (covey/policy/policy_manifest.h, with every learned group's model entry:
//      covey/nn/model_options.h, covey/policy/networked_options.h): each accepted model entry
//      must save and read back the same
//   2  an exported policy file's bytes (covey/policy/policy_file.h): an accepted file whose
//      policy.json is accepted must write a file that reads back the same policy and networks
// Anything else than an InputError on a rejected input breaks the contract. The networks' archive
// is LibTorch's and not fuzzed: files.json's sizes and SHA-256 (fuzz_file_manifest) and the
// policy file's CRC-32 stand before it.
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/nn/model_options.h"
#include "covey/policy/networked_options.h"
#include "covey/policy/policy_file.h"
#include "covey/policy/policy_manifest.h"
#include "covey/train/loop_state.h"
#include "fuzz/fuzz_support.h"

namespace {

using covey::fuzz::contract_broken;

// A model entry's JSON after one more read and write (the entry as covey would save it again).
nlohmann::json model_round_trip(const nlohmann::json& model, const std::string& where) {
  if (covey::policy::is_networked_model(model)) {
    return covey::policy::networked_options_to_json(covey::policy::networked_options_from_json(model, where));
  }
  return covey::nn::options_to_json(covey::nn::options_from_json(model, where));
}

void check_manifest(const nlohmann::json& policy) {
  const covey::policy::PolicyManifest m = covey::policy::parse_policy_manifest(policy, "policy.json");
  for (const auto& g : m.groups) {
    if (g.policy != "learn") continue;
    const nlohmann::json once = model_round_trip(g.model, "model");
    if (model_round_trip(once, "model") != once) contract_broken("model entry does not round-trip: " + once.dump());
  }
}

void check_counters(const nlohmann::json& counters) {
  covey::train::LoopState state;
  state.from_json(counters, "counters");
  const nlohmann::json once = state.to_json();
  covey::train::LoopState again;
  again.from_json(once, "counters");
  if (again.to_json() != once) contract_broken("counters do not round-trip: " + once.dump());
}

void check_policy_file(std::string_view bytes) {
  const covey::policy::PolicyFileContents file = covey::policy::parse_policy_file(bytes, "policy file");
  try {
    check_manifest(file.policy);
  } catch (const covey::InputError&) {
    return;  // a sound file around a policy.json the Policy would refuse
  }
  const std::string path = covey::fuzz::scratch_dir("checkpoint") + "/team.covey";
  covey::policy::write_policy_file(path, file.policy, file.networks, "fuzz");
  const covey::policy::PolicyFileContents back = covey::policy::read_policy_file(path);
  if (back.policy != file.policy || back.networks != file.networks) contract_broken("policy file does not round-trip");
}

// A policy.json as a trainer writes it, with `model` as its one learned group's entry.
nlohmann::json sample_policy(const std::string& env, const nlohmann::json& model) {
  return {{"format", 1},
          {"env", env},
          {"env_params", {{"N", "3"}}},
          {"algo", "mappo"},
          {"env_steps", 102400},
          {"groups", {{{"name", "agent"}, {"policy", "learn"}, {"model", model}}}}};
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  covey::fuzz::scratch_dir("checkpoint");  // made before the first input, removed at exit
  if (!covey::fuzz::writing_seeds()) return 0;
  covey::train::LoopState counters = covey::train::LoopState::starting(50'000, 100'000, 1'000'000);
  counters.stat_sums = {{"policy_loss", -0.25}, {"entropy", 1.5}};
  counters.stat_count = 2;
  covey::fuzz::write_seed("counters", std::string(1, '\0') + counters.to_json().dump());
  covey::nn::ActorCriticOptions box;
  box.num_agents = 3;
  box.obs_size = 18;
  box.state_size = 54;
  box.action_space = covey::Space::box(-1.0f, 1.0f, {5});
  box.bounded = true;
  covey::nn::ActorCriticOptions discrete;
  discrete.obs_size = 18;
  discrete.action_space = covey::Space::discrete(5);
  covey::policy::NetworkedModelOptions net;
  net.variant = covey::policy::NetVariant::kNeurComm;
  net.agents = 8;
  net.slots = 2;
  net.obs_size = 15;
  net.actions = 4;
  const nlohmann::json policies[] = {sample_policy("mpe/simple_spread", covey::nn::options_to_json(box)),
                                     sample_policy("mpe/simple_spread", covey::nn::options_to_json(discrete)),
                                     sample_policy("cacc/catchup", covey::policy::networked_options_to_json(net))};
  for (size_t i = 0; i < std::size(policies); ++i) {
    covey::fuzz::write_seed("policy-" + std::to_string(i), std::string(1, '\1') + policies[i].dump(2));
  }
  const std::string path = covey::fuzz::scratch_dir("checkpoint") + "/seed.covey";
  covey::policy::write_policy_file(path, policies[0], std::string("PK\x03\x04 covey archive bytes", 24), "run/checkpoints/000000102400");
  covey::fuzz::write_seed("policy-file", std::string(1, '\2') + covey::read_file(path));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string_view input(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
      case 1: {
        const nlohmann::json j = nlohmann::json::parse(input, nullptr, /*allow_exceptions=*/false);
        if (j.is_discarded()) return 0;  // not JSON: the JSON parser's business
        if (data[0] % 3 == 0) {
          check_counters(j);
        } else {
          check_manifest(j);
        }
        break;
      }
      default:
        check_policy_file(input);
    }
  } catch (const covey::InputError&) {
  }
  return 0;
}
