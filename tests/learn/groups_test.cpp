// The learners beyond one Discrete group: fixed and learning groups side by side, groups with
// different action spaces, Box actions, and agents without parameter sharing.
#include <gtest/gtest.h>

#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

std::string small(const std::string& algo, const std::string& env, const std::string& extra = "") {
  return "algo = \"" + algo + "\"\n[env]\nname = \"" + env + "\"\nnum_envs = 4\n" + extra +
         "\n[train]\ntotal_env_steps = 200\nlog_every = 100\neval_every = 100\neval_episodes = 4\n"
         "final_eval_episodes = 4\ntorch_threads = 1\n";
}

TEST(Groups, AdversariesLearnAgainstAFixedGoodAgent) {
  const std::string dir = temp_dir("tag");
  const auto s = train_toml(small("mappo", "mpe/simple_tag", "[groups.agent]\npolicy = \"random\""), {}, dir);
  const std::string header = read_text(dir + "/metrics.csv").substr(0, read_text(dir + "/metrics.csv").find('\n'));
  EXPECT_NE(header.find("policy_loss/adversary"), std::string::npos) << header;
  EXPECT_EQ(header.find("policy_loss/agent"), std::string::npos) << header;  // the fixed group has no learner
  EXPECT_NE(header.find("eval_return/agent"), std::string::npos) << header;
  EXPECT_TRUE(s.final_eval["groups"].contains("adversary"));
  EXPECT_TRUE(s.final_eval["groups"].contains("agent"));
  std::filesystem::remove_all(dir);
}

TEST(Groups, GroupsWithDifferentActionSpacesLearnTogether) {
  for (const char* algo : {"ippo", "maa2c"}) {
    const auto s = train_toml(small(algo, "mpe/simple_speaker_listener"));
    EXPECT_TRUE(s.final_eval["groups"].contains("speaker")) << algo;
    EXPECT_TRUE(s.final_eval["groups"].contains("listener")) << algo;
    EXPECT_EQ(s.env_steps, 200) << algo;
  }
}

TEST(Groups, BoxActionsAndIndependentNetworksPerAgent) {
  for (const char* algo : {"mappo", "ia2c"}) {
    const auto s = train_toml(small(algo, "mpe/simple_spread", "[env.params]\ncontinuous_actions = true"),
                              {"model.share_parameters=false", "model.input_norm=true"});
    const double r = s.final_eval["groups"]["agent"]["return_mean"].get<double>();
    EXPECT_TRUE(std::isfinite(r)) << algo;
    EXPECT_LT(r, 0.0) << algo;
  }
}

TEST(Groups, RewardNormalisationOptionsRun) {
  for (const char* norm : {"standardise", "scale"}) {
    const auto s = train_toml(small("ippo", "mpe/simple_spread"), {std::string("algo_params.reward_norm=") + norm});
    EXPECT_TRUE(std::isfinite(s.final_eval["groups"]["agent"]["return_mean"].get<double>())) << norm;
  }
}

}  // namespace
}  // namespace covey::testing
