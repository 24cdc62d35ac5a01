// covey replay's ACTIONS.json (covey/env/recorded_actions.h), then the checks its steps meet
// (check_env_actions: bounds, clipping, legal-action masks) and the steps themselves: the first
// byte picks the env (its defaults), the rest is the file's JSON text. Each stage must accept or
// give an InputError; accepted actions step the env from its seeded start as covey replay does.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/actions.h"
#include "covey/env/env.h"
#include "covey/env/recorded_actions.h"
#include "covey/env/registry.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto& targets = covey::fuzz::env_targets();
  if (covey::fuzz::writing_seeds()) {
    // Two steps of each env's first actions (0 or the low bound), as objects and as arrays.
    for (size_t i = 0; i < targets.size(); ++i) {
      const covey::EnvSpec& spec = targets[i].factory->spec();
      nlohmann::json by_name = nlohmann::json::object(), in_order = nlohmann::json::array();
      for (const auto& group : spec.groups) {
        for (const auto& agent : group.agents) {
          nlohmann::json a = group.action_space.is_discrete() ? nlohmann::json(0)
                                                              : nlohmann::json(std::vector<double>(group.action_size(), 0.0));
          by_name[agent] = a;
          in_order.push_back(a);
        }
      }
      const std::string& name = targets[i].file_name;
      const std::string prefix(1, static_cast<char>(i));
      covey::fuzz::write_seed(name + "-named", prefix + nlohmann::json{{"steps", {by_name, by_name}}}.dump());
      covey::fuzz::write_seed(name + "-ordered", prefix + nlohmann::json{{"steps", {in_order, in_order}}}.dump());
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  covey::fuzz::EnvTarget& t = covey::fuzz::env_target(data[0]);
  const nlohmann::json file = nlohmann::json::parse(data + 1, data + size, nullptr, /*allow_exceptions=*/false);
  if (file.is_discarded()) return 0;
  const covey::EnvSpec& spec = t.factory->spec();
  std::vector<covey::EnvActions> steps;
  try {
    steps = covey::parse_recorded_actions(file, spec, spec.episode_limit);
  } catch (const covey::InputError&) {
    return 0;
  }
  t.env->load_state(t.start);
  covey::EnvOutputs outputs(spec);
  t.env->observe(outputs.slot);
  for (auto& actions : steps) {
    if (outputs.episode_end) break;
    try {
      covey::check_env_actions(spec, actions, outputs.slot, t.factory->strict_actions());
    } catch (const covey::InputError&) {
      return 0;
    }
    t.env->step(actions.slot, outputs.slot);
  }
  return 0;
}
