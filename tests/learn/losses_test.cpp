// The shared loss pieces (covey/rl/losses.h) against values computed by hand.
#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/rl/losses.h"

namespace covey::rl {
namespace {

torch::Tensor t(std::vector<float> v) { return torch::tensor(v); }

void expect_near(const torch::Tensor& got, std::vector<float> want, float tolerance = 1e-5f) {
  ASSERT_EQ(got.numel(), static_cast<int64_t>(want.size()));
  auto flat = got.reshape({-1});
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(flat[static_cast<int64_t>(i)].item<float>(), want[i], tolerance) << "index " << i;
  }
}

TEST(Losses, MaskedMeanCountsOnlyTheActiveEntriesAndIsZeroWhenNoneIs) {
  EXPECT_FLOAT_EQ(masked_mean(t({1, 2, 30}), t({1, 1, 0})).item<float>(), 1.5f);
  EXPECT_FLOAT_EQ(masked_mean(t({1, 2, 30}), t({0, 0, 0})).item<float>(), 0.0f);
}

TEST(Losses, StandardizedAdvantagesUseTheActiveEntriesOnly) {
  // Active 1, 3: mean 2, unbiased std sqrt(2); the inactive 100 is shifted and scaled alike.
  auto a = standardize_advantages(t({1, 3, 100}), t({1, 1, 0}));
  const float s = std::sqrt(2.0f) + 1e-5f;
  expect_near(a, {-1 / s, 1 / s, 98 / s});
}

TEST(Losses, StandardizedAdvantagesWithoutAMaskUseEveryEntryAndEpsilonOneEMinusFive) {
  // 1, 1, 1, 1 + 4e-5: std 2e-5, so the epsilon 1e-5 is a third of the divisor (1e-8 would not be).
  auto x = torch::tensor({1.0, 1.0, 1.0, 1.0 + 4e-5}, torch::kFloat64);
  auto a = standardize_advantages(x);
  const double mean = 1.0 + 1e-5, std = 2e-5;
  EXPECT_NEAR(a[3].item<double>(), (1.0 + 4e-5 - mean) / (std + 1e-5), 1e-9);
  EXPECT_NEAR(a[0].item<double>(), (1.0 - mean) / (std + 1e-5), 1e-9);
}

TEST(Losses, StandardizedAdvantagesNeedTwoActiveEntries) {
  auto x = t({5, 7});
  expect_near(standardize_advantages(x, t({0, 1})), {5, 7});
}

TEST(Losses, ClippedSurrogateTakesThePessimisticSide) {
  // Ratios 1.25 and 0.5 with clip 0.2: min(1.25, 1.2) * 1 = 1.2; min(0.5 * -2, 0.8 * -2) = -1.6.
  auto s = clipped_surrogate(torch::log(t({0.5f, 0.2f})), torch::log(t({0.4f, 0.4f})), t({1, -2}), 0.2);
  expect_near(s, {1.2f, -1.6f});
}

TEST(Losses, ClippedSurrogateHasNoGradientOnTheClippedSide) {
  auto log_probs = torch::log(t({0.5f})).requires_grad_();  // ratio 1.25 > 1.2, A > 0: clipped
  clipped_surrogate(log_probs, torch::log(t({0.4f})), t({1}), 0.2).sum().backward();
  EXPECT_EQ(log_probs.grad().item<float>(), 0.0f);
  auto inside = torch::log(t({0.42f})).requires_grad_();  // ratio 1.05: d(rho A)/d log p = rho A
  clipped_surrogate(inside, torch::log(t({0.4f})), t({1}), 0.2).sum().backward();
  EXPECT_NEAR(inside.grad().item<float>(), 1.05f, 1e-5);
}

TEST(Losses, HuberIsQuadraticInsideDeltaAndLinearBeyond) {
  expect_near(huber_or_square(t({0.5f, -3.0f}), 2.0), {0.125f, 2.0f * (3.0f - 1.0f)});
  expect_near(huber_or_square(t({0.5f, -3.0f}), 0.0), {0.125f, 4.5f});
}

TEST(Losses, ValueErrorTakesTheLargerOfTheClippedAndUnclippedErrors) {
  auto values = t({0.5f, 3.0f}), old_values = t({0.0f, 2.0f}), targets = t({1.0f, 2.5f});
  // Clipped values 0.2 and 2.2: max(0.125, 0.32) and max(0.125, 0.045).
  expect_near(value_error(values, old_values, targets, 0.2, 10.0), {0.32f, 0.125f});
  expect_near(value_error(values, old_values, targets, kNoValueClip, 10.0), {0.125f, 0.125f});
  // A clip of 0 still clips, to the old values: max(0.125, 0.5) and max(0.125, 0.125).
  expect_near(value_error(values, old_values, targets, 0.0, 10.0), {0.5f, 0.125f});
}

std::vector<torch::Tensor> with_gradients(std::vector<std::vector<float>> grads, std::vector<int64_t> shape) {
  std::vector<torch::Tensor> params;
  for (const auto& g : grads) {
    auto p = torch::zeros(shape).requires_grad_();
    p.mutable_grad() = torch::tensor(g).reshape(shape);
    params.push_back(p);
  }
  return params;
}

TEST(Losses, ClipGradNormScalesToTheLimitAndReturnsTheNormBefore) {
  auto params = with_gradients({{3, 0}, {0, 4}}, {2});
  EXPECT_NEAR(clip_grad_norm(params, 1.0), 5.0, 1e-5);
  expect_near(params[0].grad(), {0.6f, 0.0f}, 1e-4f);
  expect_near(params[1].grad(), {0.0f, 0.8f}, 1e-4f);
  auto unclipped = with_gradients({{3, 0}, {0, 4}}, {2});
  EXPECT_NEAR(clip_grad_norm(unclipped, 0.0), 5.0, 1e-5);
  expect_near(unclipped[1].grad(), {0.0f, 4.0f});
}

TEST(Losses, StackedGradNormClipsPerAgentOrOverTheTeam) {
  // Two agents (rows): agent 0's gradient norm 5, agent 1's 0.5.
  auto per_agent = with_gradients({{3, 0.3f}, {4, 0.4f}}, {2});
  EXPECT_NEAR(clip_stacked_grad_norm(per_agent, 2, 1.0, true), 5.0, 1e-5);
  expect_near(per_agent[0].grad(), {0.6f, 0.3f}, 1e-4f);  // agent 1 is under the limit: unchanged
  expect_near(per_agent[1].grad(), {0.8f, 0.4f}, 1e-4f);
  auto team = with_gradients({{3, 0.3f}, {4, 0.4f}}, {2});
  const double norm = std::sqrt(25.0 + 0.25);
  EXPECT_NEAR(clip_stacked_grad_norm(team, 2, 1.0, false), norm, 1e-5);
  expect_near(team[0].grad(), {static_cast<float>(3 / norm), static_cast<float>(0.3 / norm)}, 1e-4f);
}

}  // namespace
}  // namespace covey::rl
