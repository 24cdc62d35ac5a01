// Helpers shared by the test suite: where the data lives, stepping one env from JSON actions, and
// reading the recorded reference episodes (tests/data/mpe/*.json, schema in each file).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/env.h"
#include "covey/env/registry.h"

namespace covey::testing {

// The message of the InputError that f() throws, or "" when it throws none (another exception
// fails the test that called it).
inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline std::string data_path(const std::string& relative) {
  // Built with filesystem::path: string + literal here trips GCC 12's array-bounds false positive.
  return (std::filesystem::path(COVEY_TEST_DATA_DIR) / relative).string();
}

// The *.json files under data_path(dir), sorted by name.
std::vector<std::filesystem::path> recorded_files(const std::string& dir);
// A recorded episode's reference env as covey names it: "simple_spread_v3" -> "mpe/simple_spread".
std::string mpe_env_name(const std::string& reference_env);
// "file.json simple_spread_v3 seed 0 discrete": names a recorded episode in failure messages.
std::string episode_label(const std::filesystem::path& file, const nlohmann::json& episode);
// A recorded episode's env_kwargs as covey parameters ({"N": "3", "continuous_actions": "false"}).
std::map<std::string, std::string> reference_params(const nlohmann::json& episode);
// The reference's entity name as covey writes it: spaces become underscores ("agent 0" -> "agent_0").
std::string underscored(std::string name);
// A recorded episode's initial_state and hidden choices (goal, goals, key) as a covey state JSON.
nlohmann::json reference_start_state(const nlohmann::json& episode);

// One env with its own output buffers and action arrays.
struct SingleEnv {
  SingleEnv(const std::string& name, const std::map<std::string, std::string>& params);
  void reset(uint64_t seed) { env->reset(seed, outputs.slot); }
  // Sets the actions from {"agent_0": 3, ...} or {"agent_0": [floats], ...}, validates and steps.
  void step(const nlohmann::json& actions);
  // The observation of `agent`, and its reward and flags after the last step.
  std::vector<float> obs(const std::string& agent) const;
  double reward(const std::string& agent) const;
  bool truncated(const std::string& agent) const;
  bool terminated(const std::string& agent) const;

  EnvFactory factory;
  std::unique_ptr<Env> env;
  EnvOutputs outputs;
  EnvActions actions;
};

}  // namespace covey::testing
