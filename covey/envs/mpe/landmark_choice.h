// Reading and writing a scenario's hidden landmark choice ("goal", "key", "goals.agent_0") in a
// saved state: the value is a landmark's name, as World::names holds it ("landmark_1").
//
// load_landmark_choice throws InputError naming the field's path and listing the valid landmark
// names when the field is missing, not a string, or names no landmark of the world.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "covey/envs/mpe/world.h"

namespace covey::mpe {

// The entity index of the landmark that object[key] names; `path` is the field's full name for
// messages ("goals.agent_0").
int load_landmark_choice(const nlohmann::json& object, const std::string& key, const std::string& path,
                         const World& world);

// The world's landmark names separated by spaces, for error messages.
std::string landmark_names(const World& world);

}  // namespace covey::mpe
