// Helpers for the per-scenario MPE tests: hand-built states, and the checks of what is MPE's own
// in a saved state (entity names, goal landmarks). What every env must do (determinism, an exact
// save/load round trip, wrong types, sizes and NaN rejected) is tests/env/contract_test.cpp's.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/spaces.h"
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

// One group as the reference's spaces make it: its name, agents and observation size, and its
// action space under Discrete and under Box actions.
struct ExpectedGroup {
  std::string name;
  std::vector<std::string> agents;
  int64_t obs_size;
  Space discrete, box;
};
// The env's groups, in order, are these (with its defaults plus `params`), for discrete and for
// continuous actions, and its global state is every agent's observation, concatenated.
void expect_groups(const std::string& env_name, const std::vector<ExpectedGroup>& groups, const Params& params = {});

// Observations equal, element by element, to the doubles cast to float32 (as numpy's astype).
void expect_obs(const std::vector<float>& got, const std::vector<double>& expected, const std::string& what);

// A state without its entities, with an entity under a wrong name and, when has_goal, with a
// missing or unknown goal (or one that is no landmark) is an InputError naming the field (and,
// for a goal, the valid landmarks), and the env keeps its state.
void expect_bad_states_rejected(const std::string& env_name, bool has_goal, const Params& params = {});

}  // namespace covey::testing::mpe
