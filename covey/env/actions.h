// Validation of the actions handed to envs.
//
// Envs trust their actions; these checks run first, on whole batches laid out
// [num_envs, agents, action_size]. A discrete action must be in [0, n) and, when the group has
// action masks, legal. A Box action must be finite; a value outside its bounds is clipped into
// them in place (as the reference wrappers do, in float32), or rejected when `strict`. Errors are
// InputError naming the env (for batches), the agent and the value. A rejected batch must not be
// stepped; Box elements before the bad one may already have been clipped.
#pragma once

#include <cstdint>

#include "covey/env/env.h"
#include "covey/env/spec.h"

namespace covey {

void check_discrete_actions(const AgentGroup& group, const int32_t* actions, const uint8_t* masks,
                            int64_t num_envs);
void check_box_actions(const AgentGroup& group, float* actions, int64_t num_envs, bool strict);
// Both checks over every group of one env's actions; the masks come from that env's current outputs.
void check_env_actions(const EnvSpec& spec, EnvActions& actions, const OutputSlot& current, bool strict);

}  // namespace covey
