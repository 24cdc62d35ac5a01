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

// What `covey envs` lists for every env besides its own parameters: strict_actions, then the
// parameters of each registered wrapper (observation sharing's comm_*), none lost or repeated.
TEST(EnvRegistry, FrameworkParametersAreStrictActionsThenEveryWrappers) {
  std::vector<std::string> wrappers;
  for (const EnvWrapperEntry& w : env_wrappers()) wrappers.push_back(w.name);
  EXPECT_EQ(wrappers, std::vector<std::string>{"shared_observations"});
  std::vector<std::string> names;
  for (const ParamDef& p : framework_params()) names.push_back(p.name);
  const std::vector<std::string> expected = {
      "strict_actions", "comm_topology", "comm_adjacency", "comm_hops",  "comm_range", "comm_slots",    "comm_noise",
      "comm_noise_scale", "comm_epsilon", "comm_clip",     "comm_delay", "comm_drop",  "comm_drop_fill",
  };
  EXPECT_EQ(names, expected);
  EXPECT_THROW(EnvWrapperRegistrar({"shared_observations", 0, {}, nullptr}), std::logic_error);
  EXPECT_THROW(EnvWrapperRegistrar({"another", 0, {ParamDef::boolean("comm_drop", false, "again")}, nullptr}),
               std::logic_error);
  EXPECT_EQ(framework_params().size(), expected.size());
}

}  // namespace
}  // namespace covey
