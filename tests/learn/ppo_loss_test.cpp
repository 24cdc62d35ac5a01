// The PPO losses on a fixed batch against values computed by hand.
#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/algos/ppo.h"

namespace covey::algos {
namespace {

struct Batch {
  torch::Tensor log_probs = torch::log(torch::tensor({0.5f, 0.2f}));
  torch::Tensor old_log_probs = torch::log(torch::tensor({0.4f, 0.4f}));  // ratios 1.25, 0.5
  torch::Tensor advantages = torch::tensor({1.0f, -2.0f});
  torch::Tensor values = torch::tensor({0.5f, 3.0f});
  torch::Tensor old_values = torch::tensor({0.0f, 2.0f});
  torch::Tensor targets = torch::tensor({1.0f, 2.5f});
};

TEST(PpoLoss, ClippedSurrogateAndClippedValueLoss) {
  Batch b;
  auto policy = ppo_policy_loss(b.log_probs, b.old_log_probs, b.advantages, torch::ones({2}), 0.2);
  auto value = ppo_value_loss(b.values, b.old_values, b.targets, torch::ones({2}), 0.2, 10.0, true);
  // min(1.25 * 1, 1.2 * 1) = 1.2; min(0.5 * -2, 0.8 * -2) = -1.6; loss = -(1.2 - 1.6) / 2.
  EXPECT_NEAR(policy.item<float>(), 0.2f, 1e-6);
  // Clipped values 0.2, 2.2: squared halves max(0.125, 0.32) and max(0.125, 0.045).
  EXPECT_NEAR(value.item<float>(), (0.32f + 0.125f) / 2, 1e-6);
}

TEST(PpoLoss, InactiveAgentStepsDoNotCount) {
  Batch b;
  const auto active = torch::tensor({1.0f, 0.0f});
  EXPECT_NEAR(ppo_policy_loss(b.log_probs, b.old_log_probs, b.advantages, active, 0.2).item<float>(), -1.2f, 1e-6);
  EXPECT_NEAR(ppo_value_loss(b.values, b.old_values, b.targets, active, 0.2, 10.0, true).item<float>(), 0.32f, 1e-6);
}

TEST(PpoLoss, HuberBeyondDeltaAndUnclippedValueLoss) {
  Batch b;
  b.targets = torch::tensor({4.0f, -1.0f});  // errors 3.5 and -4.0 against values 0.5, 3.0
  auto value = ppo_value_loss(b.values, b.old_values, b.targets, torch::ones({2}), 0.2, 1.0, false);
  // Huber with delta 1: |e| - 0.5 for both (a negative error counts like a positive one).
  EXPECT_NEAR(value.item<float>(), (3.0f + 3.5f) / 2, 1e-6);
}

TEST(PpoLoss, GradientOfTheClippedSideIsZero) {
  Batch b;
  auto log_probs = b.log_probs.clone().requires_grad_(true);
  ppo_policy_loss(log_probs, b.old_log_probs, b.advantages, torch::ones({2}), 0.2).backward();
  // Both samples sit on the clipped side of the min: no gradient flows to either.
  EXPECT_FLOAT_EQ(log_probs.grad()[0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(log_probs.grad()[1].item<float>(), 0.0f);
  // Inside the clip range the gradient is -ratio * A / n.
  auto near = torch::log(torch::tensor({0.42f, 0.4f})).requires_grad_(true);
  ppo_policy_loss(near, b.old_log_probs, b.advantages, torch::ones({2}), 0.2).backward();
  EXPECT_NEAR(near.grad()[0].item<float>(), -(0.42f / 0.4f) * 1.0f / 2, 1e-5);
  EXPECT_NEAR(near.grad()[1].item<float>(), 2.0f / 2, 1e-5);
}

}  // namespace
}  // namespace covey::algos
