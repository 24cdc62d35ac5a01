// Every registered env's load_state() (the START.json of covey replay, an env's part of a
// checkpoint): the first byte picks the env (its defaults), the rest is the state's JSON text.
// A rejected state must be an InputError that leaves the env as it was; an accepted one must load
// into a fresh env and save the same.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/env.h"
#include "covey/env/registry.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto& targets = covey::fuzz::env_targets();
  if (covey::fuzz::writing_seeds()) {
    for (size_t i = 0; i < targets.size(); ++i) {
      for (uint64_t seed : {2, 3}) {
        covey::EnvOutputs out(targets[i].factory->spec());
        auto env = targets[i].factory->make();
        env->reset(seed, out.slot);
        covey::fuzz::write_seed(targets[i].file_name + "-" + std::to_string(seed),
                                std::string(1, static_cast<char>(i)) + env->save_state().dump());
      }
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  covey::fuzz::EnvTarget& t = covey::fuzz::env_target(data[0]);
  const nlohmann::json state = nlohmann::json::parse(data + 1, data + size, nullptr, /*allow_exceptions=*/false);
  if (state.is_discarded()) return 0;  // not JSON: the JSON parser's business, before any env's
  t.env->load_state(t.start);
  const std::string before = t.env->save_state().dump();
  try {
    t.env->load_state(state);
  } catch (const covey::InputError&) {
    if (t.env->save_state().dump() != before) covey::fuzz::contract_broken(t.name + ": a rejected state changed the env");
    return 0;
  }
  const nlohmann::json saved = t.env->save_state();
  auto fresh = t.factory->make();
  try {
    fresh->load_state(saved);
  } catch (const covey::InputError& e) {
    covey::fuzz::contract_broken(t.name + ": the saved form of an accepted state is rejected: " + e.what());
  }
  if (fresh->save_state() != saved) covey::fuzz::contract_broken(t.name + ": an accepted state does not round-trip");
  return 0;
}
