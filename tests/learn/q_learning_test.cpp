// The value-based pieces (covey/rl/q_learning.h, covey/nn/mixers.h) on hand-built tensors:
// double-Q targets, legal-action masks, epsilon-greedy exploration, the schedule, target updates,
// and QMIX's monotonicity.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/nn/mixers.h"
#include "covey/rl/q_learning.h"

namespace covey::rl {
namespace {

TEST(QLearning, DoubleQTakesTheTargetAtTheOnlineArgmaxOverLegalActions) {
  const auto target = torch::tensor({{1.0f, 5.0f, 3.0f}});
  const auto online = torch::tensor({{4.0f, 0.0f, 1.0f}});
  EXPECT_FLOAT_EQ(next_state_values(target, online, {}, true)[0].item<float>(), 1.0f);  // online argmax 0
  EXPECT_FLOAT_EQ(next_state_values(target, online, {}, false)[0].item<float>(), 5.0f);  // max of target
  const auto mask = torch::tensor({{0, 1, 1}}, torch::kUInt8);
  EXPECT_FLOAT_EQ(next_state_values(target, online, mask, true)[0].item<float>(), 3.0f);  // online argmax 2
  const auto only_first = torch::tensor({{1, 0, 0}}, torch::kUInt8);
  EXPECT_FLOAT_EQ(next_state_values(target, online, only_first, false)[0].item<float>(), 1.0f);
  EXPECT_EQ(masked_argmax(online, mask)[0].item<int64_t>(), 2);
}

TEST(QLearning, TdTargetsAddTheDiscountedNextValue) {
  const auto y = td_targets(torch::tensor({1.0f, 2.0f}), torch::tensor({0.9f, 0.0f}), torch::tensor({10.0f, 10.0f}));
  EXPECT_FLOAT_EQ(y[0].item<float>(), 10.0f);
  EXPECT_FLOAT_EQ(y[1].item<float>(), 2.0f);  // terminated: no bootstrap
}

TEST(QLearning, EpsilonGreedyIsGreedyAtZeroAndNeverIllegal) {
  torch::manual_seed(1);
  const auto q = torch::tensor({{0.0f, 2.0f, 1.0f, 3.0f}}).expand({500, 4}).contiguous();
  auto mask = torch::tensor({{1, 1, 1, 0}}, torch::kUInt8).expand({500, 4}).contiguous();
  EXPECT_TRUE(epsilon_greedy(q, mask, 0.0).eq(1).all().item<bool>());
  const auto explored = epsilon_greedy(q, mask, 1.0);
  EXPECT_FALSE(explored.eq(3).any().item<bool>());
  for (int a = 0; a < 3; ++a) EXPECT_GT(explored.eq(a).sum().item<int64_t>(), 100) << a;
  const auto half = epsilon_greedy(q, mask, 0.5);
  const double greedy = half.eq(1).to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(greedy, 0.5 + 0.5 / 3.0, 0.06);
}

TEST(QLearning, LinearScheduleDecaysThenStaysFlat) {
  EXPECT_DOUBLE_EQ(linear_schedule(1.0, 0.05, 100, 0), 1.0);
  EXPECT_DOUBLE_EQ(linear_schedule(1.0, 0.05, 100, 50), 0.525);
  EXPECT_DOUBLE_EQ(linear_schedule(1.0, 0.05, 100, 100), 0.05);
  EXPECT_DOUBLE_EQ(linear_schedule(1.0, 0.05, 100, 1000), 0.05);
  EXPECT_DOUBLE_EQ(linear_schedule(1.0, 0.05, 0, 0), 0.05);
}

TEST(QLearning, ExponentialScheduleIsGeometricAndReachesTheFinishAtTheSameHorizon) {
  EXPECT_DOUBLE_EQ(exponential_schedule(1.0, 0.01, 100, 0), 1.0);
  EXPECT_NEAR(exponential_schedule(1.0, 0.01, 100, 50), 0.1, 1e-12);  // halfway in log space
  EXPECT_DOUBLE_EQ(exponential_schedule(1.0, 0.01, 100, 100), 0.01);
  EXPECT_DOUBLE_EQ(exponential_schedule(1.0, 0.01, 100, 5000), 0.01);
  // The rescue study's 1% a unit from 1 to 0.01: 458 units.
  EXPECT_NEAR(exponential_schedule(1.0, 0.01, 458, 1), 0.99, 1e-4);
  EXPECT_DOUBLE_EQ(exponential_schedule(0.0, 0.01, 100, 3), 0.01);
}

TEST(QLearning, PartialTargetsMoveThatPartOfTheWay) {
  const auto old = torch::tensor({1.0f, -2.0f}), target = torch::tensor({3.0f, 2.0f});
  EXPECT_TRUE(torch::allclose(partial_targets(old, target, 0.9), torch::tensor({2.8f, 1.6f})));
  EXPECT_TRUE(torch::equal(partial_targets(old, target, 1.0), target));
}

TEST(QLearning, SoftUpdateMovesTheTargetByTauAndOneCopies) {
  torch::manual_seed(2);
  torch::nn::Linear online(3, 2), target(3, 2);
  const auto before = target->weight.clone();
  soft_update(*target, *online, 0.25);
  EXPECT_TRUE(torch::allclose(target->weight, 0.75 * before + 0.25 * online->weight));
  soft_update(*target, *online, 1.0);
  EXPECT_TRUE(torch::equal(target->weight, online->weight));
  EXPECT_TRUE(torch::equal(target->bias, online->bias));
}

TEST(QMixer, QTotIsMonotonicInEveryAgentsQ) {
  torch::manual_seed(3);
  nn::QMixer mixer(nn::QMixerOptions{4, 6, 8, 16, 2});
  const auto state = torch::randn({64, 6});
  auto q = torch::randn({64, 4}, torch::requires_grad());
  mixer->forward(q, state).sum().backward();
  EXPECT_GE(q.grad().min().item<float>(), 0.0f);
  EXPECT_GT(q.grad().max().item<float>(), 0.0f);
  // One hypernetwork layer keeps it too; the mixer's output depends on the state.
  nn::QMixer shallow(nn::QMixerOptions{4, 6, 8, 16, 1});
  auto q1 = torch::randn({64, 4}, torch::requires_grad());
  shallow->forward(q1, state).sum().backward();
  EXPECT_GE(q1.grad().min().item<float>(), 0.0f);
  const auto same_q = torch::zeros({2, 4});
  const auto out = mixer->forward(same_q, torch::randn({2, 6}));
  EXPECT_NE(out[0].item<float>(), out[1].item<float>());
  EXPECT_TRUE(torch::equal(nn::vdn_mix(torch::tensor({{1.0f, 2.0f, 3.0f}})), torch::tensor({6.0f})));
}

}  // namespace
}  // namespace covey::rl
