// The MPE family's entries for the env registry.
#pragma once

#include <vector>

#include "covey/env/registry.h"

namespace covey::mpe {
void register_envs(std::vector<EnvEntry>& into);
}  // namespace covey::mpe
