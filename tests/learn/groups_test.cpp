// The learners beyond one Discrete group: fixed and learning groups side by side, groups with
// different action spaces, Box actions, agents without parameter sharing, and the reward
// normalisations.
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "covey/policy/policy.h"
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
  // The checkpoint holds a network for the learning group only; the evaluation plays both.
  const auto policy = policy::Policy::load(dir);
  ASSERT_EQ(policy.num_groups(), 2u);
  EXPECT_EQ(policy.group_name(0), "adversary");
  EXPECT_TRUE(policy.learned(0));
  EXPECT_FALSE(policy.learned(1));
  EXPECT_TRUE(s.final_eval["groups"].contains("agent"));
  std::filesystem::remove_all(dir);
}

TEST(Groups, GroupsWithDifferentActionSpacesLearnTogether) {
  for (const char* algo : {"ippo", "maa2c"}) {
    const std::string dir = temp_dir("speaker_listener");
    const auto s = train_toml(small(algo, "mpe/simple_speaker_listener"), {}, dir);
    EXPECT_EQ(s.env_steps, 200) << algo;
    // Both groups are updated in every update: each has its critic's (squared) error in every
    // row, never 0 for a critic that was fitted ...
    for (const char* group : {"speaker", "listener"}) {
      const auto losses = metrics_column(dir, std::string("value_loss/") + group);
      ASSERT_EQ(losses.size(), 2u) << algo << " " << group;
      for (const auto& v : losses) EXPECT_GT(v.empty() ? 0.0 : std::stod(v), 0.0) << algo << " " << group;
    }
    // ... and its own network, whose actions are its own space's (speaker Discrete(3), listener
    // Discrete(5)).
    const auto policy = policy::Policy::load(dir);
    ASSERT_EQ(policy.num_groups(), 2u);
    const std::pair<int64_t, int64_t> sizes[] = {{3, 3}, {11, 5}};  // (obs size, actions) per group
    for (size_t g = 0; g < 2; ++g) {
      ASSERT_TRUE(policy.learned(g)) << algo << " " << policy.group_name(g);
      auto model = policy.model(g);
      ASSERT_TRUE(model) << algo << " " << policy.group_name(g);
      torch::NoGradGuard no_grad;
      const auto probs = model->policy(model->actor_input(torch::zeros({1, 1, sizes[g].first}))).probs();
      EXPECT_EQ(probs.size(-1), sizes[g].second) << algo << " " << policy.group_name(g);
    }
    std::filesystem::remove_all(dir);
  }
}

TEST(Groups, BoxActionsAndIndependentNetworksPerAgent) {
  for (const char* algo : {"mappo", "ia2c"}) {
    const std::string dir = temp_dir("box");
    train_toml(small(algo, "mpe/simple_spread", "[env.params]\ncontinuous_actions = true"),
               {"model.share_parameters=false", "model.input_norm=true"}, dir);
    const auto policy = policy::Policy::load(dir);
    auto model = policy.model(0);
    ASSERT_TRUE(model) << algo;
    // One observation shown to all three agents: with one network per agent each answers with its
    // own Gaussian mean (a shared network, without agent ids, would give three equal answers).
    torch::manual_seed(1);
    const auto obs = torch::randn({1, 1, 18}).expand({1, 3, 18}).contiguous();
    torch::NoGradGuard no_grad;
    const auto mean = model->policy(model->actor_input(obs)).mode();
    ASSERT_EQ(mean.sizes(), (std::vector<int64_t>{1, 3, 5})) << algo;  // Box(0, 1, (5,)) per agent
    EXPECT_EQ(mean.scalar_type(), torch::kFloat32) << algo;
    for (int a = 1; a < 3; ++a) {
      EXPECT_GT((mean[0][a] - mean[0][0]).abs().max().item<float>(), 1e-4) << algo << ": agent " << a
                                                                            << " acts as agent 0";
    }
    std::filesystem::remove_all(dir);
  }
}

// Both reward normalisations divide out the rewards' scale: the bandit paying 100 instead of 1
// trains as the one paying 1 (the critics' value losses agree to float32 rounding, amplified a
// little by training), while without normalisation the critics see returns 100 times larger and
// squared errors about 2000 times larger (10^4 before the critic starts to fit them). value_norm is off so that the critic regresses the rewards as the learner passes them.
TEST(Groups, RewardNormalisationRemovesTheRewardScale) {
  auto value_losses = [](const std::string& norm, const std::string& reward_scale) {
    const std::string dir = temp_dir("reward_norm");
    train_toml(small("ippo", "toy/bandit", "[env.params]\nreward_scale = " + reward_scale),
               {"algo_params.reward_norm=" + norm, "algo_params.value_norm=false", "train.final_eval_episodes=0"},
               dir);
    std::vector<double> losses;
    for (const auto& v : metrics_column(dir, "value_loss/agent")) losses.push_back(std::stod(v));
    std::filesystem::remove_all(dir);
    return losses;
  };
  for (const char* norm : {"standardise", "scale"}) {
    const auto one = value_losses(norm, "1"), hundred = value_losses(norm, "100");
    ASSERT_EQ(one.size(), 2u) << norm;
    ASSERT_EQ(hundred.size(), 2u) << norm;
    for (size_t u = 0; u < 2; ++u) EXPECT_NEAR(hundred[u], one[u], 1e-3 * one[u]) << norm << " update " << u + 1;
  }
  const auto one = value_losses("none", "1"), hundred = value_losses("none", "100");
  ASSERT_EQ(one.size(), 2u);
  ASSERT_EQ(hundred.size(), 2u);
  EXPECT_GT(hundred[0], 100 * one[0]);
}

}  // namespace
}  // namespace covey::testing
