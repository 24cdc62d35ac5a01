// The contract every registered env keeps (covey/env/env.h), checked over the whole registry.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "covey/env/registry.h"

namespace covey {
namespace {

// Families register themselves from objects nothing references; one the linker dropped, or one
// that failed to register, is missing here.
TEST(EnvRegistry, ListsEveryFamilysEnvsSortedByName) {
  std::vector<std::string> names;
  for (const EnvEntry& entry : env_registry()) names.push_back(entry.name);
  const std::vector<std::string> expected = {
      "cacc/catchup",         "cacc/slowdown",       "mpe/simple_adversary",       "mpe/simple_crypto",
      "mpe/simple_push",      "mpe/simple_reference", "mpe/simple_speaker_listener", "mpe/simple_spread",
      "mpe/simple_tag",       "mpe/simple_world_comm", "toy/bandit",                "toy/memory",
      "toy/two_step",
  };
  EXPECT_EQ(names, expected);
}

TEST(EnvRegistry, ANameRegisteredTwiceIsAProgrammingError) {
  const EnvEntry again = find_env("toy/bandit");
  EXPECT_THROW(EnvRegistrar({again}), std::logic_error);
  EXPECT_EQ(env_registry().size(), 13u);
}

}  // namespace
}  // namespace covey
