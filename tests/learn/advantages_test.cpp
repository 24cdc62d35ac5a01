// GAE and n-step returns against hand-computed examples, with termination and truncation.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/rl/advantages.h"

namespace covey::rl {
namespace {

torch::Tensor t(std::vector<float> v) { return torch::tensor(v); }

void expect_near(const torch::Tensor& got, std::vector<float> want) {
  ASSERT_EQ(got.numel(), static_cast<int64_t>(want.size()));
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i].item<float>(), want[i], 1e-5) << "index " << i;
}

// Three steps of one agent: step 1 ends an episode, step 2 runs past the rollout's end (its next
// value is V(s_3) = 2). gamma 0.9, lambda 0.8.
TEST(Advantages, GaeBootstrapsFromTheFinalObservationOnTruncation) {
  auto values_all = t({0.5f, 1.0f, 1.5f, 2.0f});
  auto final_values = t({0.0f, 4.0f, 0.0f});
  auto continues = t({1, 0, 1});
  auto truncated = t({0, 1, 0});
  auto next = bootstrap_values(values_all, final_values, continues, truncated);
  expect_near(next, {1.0f, 4.0f, 2.0f});
  auto adv = gae_advantages(t({1, 2, 3}), values_all.slice(0, 0, 3), next, continues, 0.9, 0.8);
  // delta = r + 0.9 next - V: 1.4, 4.6, 3.3; A2 = 3.3, A1 = 4.6 (episode boundary), A0 = 1.4 + 0.72 * 4.6.
  expect_near(adv, {4.712f, 4.6f, 3.3f});
}

TEST(Advantages, GaeDoesNotBootstrapAfterTermination) {
  auto values_all = t({0.5f, 1.0f, 1.5f, 2.0f});
  auto continues = t({1, 0, 1});
  auto truncated = t({0, 0, 0});  // step 1 terminated: no final value counts
  auto next = bootstrap_values(values_all, t({0, 4, 0}), continues, truncated);
  expect_near(next, {1.0f, 0.0f, 2.0f});
  auto adv = gae_advantages(t({1, 2, 3}), values_all.slice(0, 0, 3), next, continues, 0.9, 0.8);
  expect_near(adv, {1.4f + 0.72f * 1.0f, 1.0f, 3.3f});
}

TEST(Advantages, GaeWithLambdaOneIsTheDiscountedReturnMinusValue) {
  auto values_all = t({0.0f, 0.0f, 0.0f, 5.0f});
  auto continues = t({1, 1, 1});
  auto next = bootstrap_values(values_all, t({0, 0, 0}), continues, t({0, 0, 0}));
  auto adv = gae_advantages(t({1, 1, 1}), values_all.slice(0, 0, 3), next, continues, 0.5, 1.0);
  expect_near(adv, {1 + 0.5f + 0.25f + 0.125f * 5, 1 + 0.5f + 0.25f * 5, 1 + 0.5f * 5});
}

TEST(Advantages, NStepReturnsStopAtEpisodeAndRolloutEnds) {
  auto next = t({1.0f, 4.0f, 2.0f});  // from the truncation example above
  auto returns = n_step_returns(t({1, 2, 3}), next, t({1, 0, 1}), 0.9, 2);
  // G0 = 1 + 0.9 * 2 + 0.81 * 4; G1 = 2 + 0.9 * 4 (episode ends); G2 = 3 + 0.9 * 2 (rollout ends).
  expect_near(returns, {6.04f, 5.6f, 4.8f});
  auto one_step = n_step_returns(t({1, 2, 3}), next, t({1, 0, 1}), 0.9, 1);
  expect_near(one_step, {1 + 0.9f * 1.0f, 2 + 0.9f * 4.0f, 3 + 0.9f * 2.0f});
}

TEST(Advantages, ShapesBroadcastOverEnvsAndAgents) {
  auto rewards = torch::ones({4, 3, 2});
  auto values = torch::zeros({5, 3, 2});
  auto continues = torch::ones({4, 3, 2});
  auto next = bootstrap_values(values, torch::zeros({4, 3, 2}), continues, torch::zeros({4, 3, 2}));
  auto adv = gae_advantages(rewards, values.slice(0, 0, 4), next, continues, 1.0, 1.0);
  EXPECT_EQ(adv.sizes(), rewards.sizes());
  EXPECT_FLOAT_EQ(adv[0][2][1].item<float>(), 4.0f);
  EXPECT_FLOAT_EQ(adv[3][0][0].item<float>(), 1.0f);
}

}  // namespace
}  // namespace covey::rl
