// COMA's counterfactual pieces (covey/rl/counterfactual.h) against values computed by hand, and
// what COMA refuses. Its learning: tests/learn/solve_toy_test.cpp.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/rl/counterfactual.h"
#include "tests/learn/learn_test_support.h"

namespace covey::rl {
namespace {

TEST(Counterfactual, EachAgentSeesEveryOtherAgentsActionButNotItsOwn) {
  // Two agents with three actions: agent 0 took 2, agent 1 took 0.
  auto joint = others_joint_actions(torch::tensor({2, 0}, torch::kInt64), 3);
  ASSERT_EQ(joint.sizes(), (std::vector<int64_t>{2, 6}));
  EXPECT_TRUE(torch::equal(joint, torch::tensor({{0.f, 0.f, 0.f, 1.f, 0.f, 0.f}, {0.f, 0.f, 1.f, 0.f, 0.f, 0.f}})));
  // Leading dimensions (time, envs) pass through.
  auto batched = others_joint_actions(torch::tensor({{{2, 0}}, {{1, 1}}}, torch::kInt64), 3);
  ASSERT_EQ(batched.sizes(), (std::vector<int64_t>{2, 1, 2, 6}));
  EXPECT_TRUE(torch::equal(batched[0][0], joint));
  EXPECT_TRUE(torch::equal(batched[1][0], torch::tensor({{0.f, 0.f, 0.f, 0.f, 1.f, 0.f}, {0.f, 1.f, 0.f, 0.f, 0.f, 0.f}})));
}

TEST(Counterfactual, AdvantageIsTheTakenActionsValueLessThePolicysExpectation) {
  auto q = torch::tensor({{1.f, 2.f, 4.f}, {3.f, -1.f, 0.f}});
  auto probs = torch::tensor({{0.5f, 0.25f, 0.25f}, {0.2f, 0.2f, 0.6f}});
  auto actions = torch::tensor({2, 0}, torch::kInt64);
  // Agent 0: 4 - (0.5 + 0.5 + 1) = 2; agent 1: 3 - (0.6 - 0.2 + 0) = 2.6.
  auto a = counterfactual_advantages(q, probs, actions);
  EXPECT_NEAR(a[0].item<float>(), 2.0f, 1e-6f);
  EXPECT_NEAR(a[1].item<float>(), 2.6f, 1e-6f);
  // A policy certain of the action it took gains nothing over its own baseline.
  auto certain = torch::one_hot(actions, 3).to(torch::kFloat32);
  EXPECT_TRUE(torch::allclose(counterfactual_advantages(q, certain, actions), torch::zeros({2})));
}

// COMA's critic scores Discrete actions, and its bootstrap samples the team's actions from a
// feed-forward policy: a Box group or a recurrent model is refused before training, saying why.
TEST(Coma, RefusesBoxActionsAndRecurrentModels) {
  const std::string toml =
      "algo = \"coma\"\n[env]\nname = \"mpe/simple_spread\"\nnum_envs = 2\n[train]\ntotal_env_steps = 100\n";
  auto message = [&](const std::vector<std::string>& overrides) {
    return covey::testing::train_input_error(toml, overrides);
  };
  EXPECT_NE(message({"env.params.continuous_actions=true"}).find("group 'agent' has Box actions"), std::string::npos)
      << message({"env.params.continuous_actions=true"});
  EXPECT_NE(message({"model.recurrent=true"}).find("model.recurrent = true"), std::string::npos)
      << message({"model.recurrent=true"});
}

}  // namespace
}  // namespace covey::rl
