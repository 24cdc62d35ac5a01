// Helpers shared by the test suite: where the data lives, and stepping one env from JSON actions.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/env/env.h"
#include "covey/env/registry.h"

namespace covey::testing {

inline std::string data_path(const std::string& relative) { return std::string(COVEY_TEST_DATA_DIR) + "/" + relative; }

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
  std::vector<std::vector<int32_t>> discrete;
  std::vector<std::vector<float>> box;
  ActionSlot actions;
};

}  // namespace covey::testing
