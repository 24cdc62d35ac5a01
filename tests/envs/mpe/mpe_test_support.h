// Helpers for the per-scenario MPE tests: hand-built states, random episodes, and the checks
// every scenario must pass (determinism, an exact save/load round trip, bad state JSON rejected
// with an error naming the field and the env left unchanged).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/random.h"
#include "tests/test_support.h"

namespace covey::testing::mpe {

using Params = std::map<std::string, std::string>;

// {"name": name, "p_pos": [x, y], "p_vel": [vx, vy]}; add "c" to it for an agent that speaks.
nlohmann::json entity(const std::string& name, double x, double y, double vx = 0, double vy = 0);
// {"entities": [...]}, plus "goal" when it is not empty.
nlohmann::json state_of(const std::vector<nlohmann::json>& entities, const std::string& goal = "");

// Loads `state` and writes its observations, so env.obs() shows them.
void load(SingleEnv& env, const nlohmann::json& state);
// One step with every agent taking `action` (discrete: the no-op 0 unless given).
void step_all(SingleEnv& env, int action = 0);

// Observations equal, element by element, to the doubles cast to float32 (as numpy's astype).
void expect_obs(const std::vector<float>& got, const std::vector<double>& expected, const std::string& what);

// Random valid actions for every agent ({"agent_0": 3} or {"agent_0": [floats]}).
nlohmann::json random_actions(const EnvSpec& spec, FastRandom& random);

// What one step produced, for exact comparison.
struct StepRecord {
  std::map<std::string, std::vector<float>> obs;
  std::map<std::string, double> rewards;
  std::vector<double> metrics;
  bool operator==(const StepRecord&) const = default;
};
std::vector<StepRecord> run(SingleEnv& env, const std::vector<nlohmann::json>& actions);

// The shared checks, run for discrete and continuous actions.
void expect_deterministic(const std::string& env_name, const Params& params = {});
void expect_round_trip(const std::string& env_name, const Params& params = {});
// Every corruption of a saved state (missing field, wrong entity name, wrong array length, NaN,
// wrong entity count and, when has_goal, a missing or unknown goal) is an InputError naming the
// field, and the env keeps its state.
void expect_bad_states_rejected(const std::string& env_name, bool has_goal, const Params& params = {});

}  // namespace covey::testing::mpe
