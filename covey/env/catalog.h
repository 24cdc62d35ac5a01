// What a registered env offers, as JSON: its groups (agents, observation shape, action space,
// action masks, entity set, the scripted policies a config may name), global state shape, episode
// limit, metrics and every parameter it accepts (its own and the framework's: type, default,
// range, doc). `covey envs --json` prints it; the Python module reads its spec from it.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/spaces.h"
#include "covey/env/registry.h"

namespace covey {

// {"type": "Discrete", "n"} or {"type": "Box", "low", "high", "shape"}.
nlohmann::ordered_json space_json(const Space& space);
// The env's entry with the spec its factory made (shapes follow from the parameters).
nlohmann::ordered_json env_catalog_json(const EnvEntry& entry, const EnvSpec& spec);
// The entry's own parameters, then the framework's.
std::vector<ParamDef> all_env_params(const EnvEntry& entry);

}  // namespace covey
