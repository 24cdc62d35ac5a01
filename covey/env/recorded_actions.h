// Recorded actions (covey replay's ACTIONS.json): {"steps": [...]}, each step an object of agent
// actions ({"agent_0": 3, ...}) or an array of them in the env's agent order ([3, 0, 1, ...]): an
// integer per agent for Discrete spaces, an array of numbers for Box spaces.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/env.h"

namespace covey {

// Every step's actions, in the buffers an env takes them from. Types, lengths, agent names, the
// step count (at most steps_left) and Discrete ranges are checked here, with an InputError naming
// the step and agent ("steps[2].agent_1 is 7, outside Discrete(5)"); Box bounds and legal-action
// masks depend on the state the step meets, and are check_env_actions()'s (covey/env/actions.h).
std::vector<EnvActions> parse_recorded_actions(const nlohmann::json& file, const EnvSpec& spec, int64_t steps_left);

}  // namespace covey
