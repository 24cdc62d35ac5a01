// The env registry's contents: every family registers its envs here.
#include <algorithm>

#include "covey/env/registry.h"
#include "covey/envs/cacc/cacc_env.h"
#include "covey/envs/mpe/register.h"
#include "covey/envs/toy/toy_envs.h"

namespace covey {

const std::vector<EnvEntry>& env_registry() {
  static const std::vector<EnvEntry> all = [] {
    std::vector<EnvEntry> entries;
    cacc::register_envs(entries);
    mpe::register_envs(entries);
    toy::register_envs(entries);
    std::sort(entries.begin(), entries.end(), [](const EnvEntry& a, const EnvEntry& b) { return a.name < b.name; });
    return entries;
  }();
  return all;
}

}  // namespace covey
