// state.json's runner part as every training family reads it (covey/rl/training_envs.h): the env
// steps counter, the scripted groups' generator, the episode tally (partial returns, pending
// episodes and their records) and each env's state. The first byte picks the env (its defaults,
// two envs stepped into their first episodes), the rest is the runner's JSON text. A rejected
// state must be an InputError that leaves the runner as it was; an accepted one must load into a
// fresh runner and save the same.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/rl/training_envs.h"
#include "fuzz/fuzz_support.h"

namespace {

constexpr int64_t kEnvs = 2;
constexpr uint64_t kSeed = 1;
// Steps before the seed is saved: past MPE's 25-step episodes, so that the tally holds episodes
// not yet taken and the seeds carry pending records.
constexpr int kSteps = 30;

struct RunnerTarget {
  std::unique_ptr<covey::rl::TrainingEnvs> envs;
  nlohmann::json start;
};

std::unique_ptr<covey::rl::TrainingEnvs> make_envs(const covey::fuzz::EnvTarget& t) {
  std::vector<covey::rl::GroupControl> control(t.factory->spec().groups.size());
  return std::make_unique<covey::rl::TrainingEnvs>(*t.factory, kEnvs, 1, kSeed, std::move(control));
}

nlohmann::json saved(const covey::rl::TrainingEnvs& envs) {
  nlohmann::json out;
  envs.save_json(out);
  return out;
}

std::vector<RunnerTarget>& runner_targets() {
  static std::vector<RunnerTarget> targets = [] {
    std::vector<RunnerTarget> out;
    for (const auto& t : covey::fuzz::env_targets()) {
      RunnerTarget r{make_envs(t), {}};
      for (int s = 0; s < kSteps; ++s) r.envs->step();  // every action 0: legal in every space
      r.start = saved(*r.envs);
      out.push_back(std::move(r));
    }
    return out;
  }();
  return targets;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto& targets = runner_targets();
  if (covey::fuzz::writing_seeds()) {
    for (size_t i = 0; i < targets.size(); ++i) {
      covey::fuzz::write_seed(covey::fuzz::env_targets()[i].file_name,
                              std::string(1, static_cast<char>(i)) + targets[i].start.dump());
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t index = data[0] % runner_targets().size();
  RunnerTarget& r = runner_targets()[index];
  const covey::fuzz::EnvTarget& t = covey::fuzz::env_targets()[index];
  const nlohmann::json state = nlohmann::json::parse(data + 1, data + size, nullptr, /*allow_exceptions=*/false);
  if (state.is_discarded()) return 0;  // not JSON: the JSON parser's business
  r.envs->load_json(r.start, "runner state");
  const std::string before = saved(*r.envs).dump();
  try {
    r.envs->load_json(state, "runner state");
  } catch (const covey::InputError&) {
    if (saved(*r.envs).dump() != before) covey::fuzz::contract_broken(t.name + ": a rejected state changed the runner");
    return 0;
  }
  const nlohmann::json accepted = saved(*r.envs);
  auto fresh = make_envs(t);
  try {
    fresh->load_json(accepted, "runner state");
  } catch (const covey::InputError& e) {
    covey::fuzz::contract_broken(t.name + ": the saved form of an accepted state is rejected: " + e.what());
  }
  if (saved(*fresh) != accepted) covey::fuzz::contract_broken(t.name + ": an accepted state does not round-trip");
  return 0;
}
