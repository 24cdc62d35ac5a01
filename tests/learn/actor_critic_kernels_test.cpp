// The hand-written on-policy steps (covey/algos/actor_critic_kernels.h) against LibTorch's
// autograd on the same networks and minibatch: the losses' figures and every parameter's gradient
// must agree to float rounding, for PPO's losses and A2C's, across the cases the kernels branch on
// (input LayerNorm or not, ReLU or tanh, action masks, rows outside the clip range, inactive rows,
// Huber's two pieces, the value clip on and off).
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/algos/ppo.h"
#include "covey/algos/actor_critic_kernels.h"
#include "covey/rl/losses.h"

namespace covey::algos {
namespace {

struct Variant {
  bool layer_norm;
  nn::Activation activation;
  bool masked;
};

nn::ActorCriticOptions options(const Variant& v) {
  nn::ActorCriticOptions o;
  o.num_agents = 3;
  o.obs_size = 18;
  o.state_size = 54;
  o.action_space = Space::discrete(5);
  o.hidden = 32;
  o.activation = v.activation;
  o.input_layer_norm = v.layer_norm;
  o.centralised_critic = true;
  return o;
}

// A minibatch as ppo.cpp's rows give it, [n, 1, ...].
struct Minibatch {
  torch::Tensor actor_in, critic_in, mask, actions, old_log_probs, advantages, active, old_values, targets;
};

Minibatch minibatch(nn::GroupActorCritic& model, int64_t n, bool masked) {
  Minibatch b;
  b.actor_in = torch::randn({n, 1, 18}) * 2.0;
  b.critic_in = torch::randn({n, 1, 57});
  b.actions = torch::randint(0, 5, {n, 1}, torch::kInt64);
  if (masked) {
    b.mask = torch::rand({n, 1, 5}) > 0.4;
    b.mask.scatter_(-1, b.actions.unsqueeze(-1), true);  // the taken action was allowed
  }
  torch::NoGradGuard no_grad;
  // Old log-probabilities off the current ones by up to +-0.5: ratios inside and outside 1 +- 0.2.
  b.old_log_probs = model->policy(b.actor_in, b.mask).log_prob(b.actions) + (torch::rand({n, 1}) - 0.5);
  b.advantages = torch::randn({n, 1});
  b.active = (torch::rand({n, 1}) > 0.2).to(torch::kFloat32);
  b.old_values = model->value(b.critic_in) + (torch::rand({n, 1}) - 0.5) * 0.8;
  b.targets = torch::randn({n, 1}) * 3.0;  // errors past a Huber delta of 1
  return b;
}

std::vector<torch::Tensor> grads(const std::vector<torch::Tensor>& params) {
  std::vector<torch::Tensor> g;
  for (const auto& p : params) g.push_back(p.grad().clone());
  return g;
}

void expect_close(const std::vector<torch::Tensor>& got, const std::vector<torch::Tensor>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < got.size(); ++k) {
    const double scale = want[k].abs().max().item<double>();
    const double diff = (got[k] - want[k]).abs().max().item<double>();
    EXPECT_LE(diff, 1e-4 * scale + 1e-7) << what << " parameter " << k << " (largest gradient " << scale << ")";
  }
}

class ActorCriticKernelsTest : public ::testing::TestWithParam<Variant> {};

TEST_P(ActorCriticKernelsTest, FiguresAndGradientsMatchAutograd) {
  torch::manual_seed(7);
  nn::GroupActorCritic model(options(GetParam()));
  ASSERT_TRUE(ActorCriticKernels::supports(model));
  ActorCriticKernels kernels(model);
  const auto b = minibatch(model, 300, GetParam().masked);
  const double clip = 0.2, entropy_coef = 0.01;

  // LibTorch: the losses ppo.cpp builds, through autograd.
  auto dist = model->policy(b.actor_in, b.mask);
  auto log_probs = dist.log_prob(b.actions);
  auto entropy = rl::masked_mean(dist.entropy(), b.active);
  auto policy_loss = ppo_policy_loss(log_probs, b.old_log_probs, b.advantages, b.active, clip);
  (policy_loss - entropy_coef * entropy).backward();
  const auto actor_want = grads(model->actor_parameters());
  torch::Tensor ratio;
  {
    torch::NoGradGuard no_grad;
    ratio = torch::exp(log_probs - b.old_log_probs);
  }
  const double clipped = rl::masked_mean(((ratio - 1.0).abs() > clip).to(torch::kFloat32), b.active).item<double>();
  ASSERT_GT(clipped, 0.1);  // the batch reaches both sides of the clip
  ASSERT_LT(clipped, 0.9);

  const auto f = kernels.surrogate_forward(b.actor_in, b.mask, b.actions, b.old_log_probs, b.advantages, b.active, clip,
                                       entropy_coef);
  kernels.actor_backward();
  EXPECT_NEAR(f.policy_loss, policy_loss.item<double>(), 1e-5);
  EXPECT_NEAR(f.entropy, entropy.item<double>(), 1e-5);
  EXPECT_NEAR(f.clip_fraction, clipped, 1e-6);
  EXPECT_NEAR(f.approx_kl,
              rl::masked_mean((ratio - 1.0) - (log_probs.detach() - b.old_log_probs), b.active).item<double>(), 1e-5);
  expect_close(grads(model->actor_parameters()), actor_want, "actor");

  for (const bool clip_value : {true, false}) {
    for (const double delta : {1.0, 10.0, 0.0}) {
      const std::string what = "critic, clip_value " + std::to_string(clip_value) + ", huber_delta " +
                               std::to_string(delta);
      for (auto& p : model->critic_parameters()) p.mutable_grad() = torch::Tensor();
      auto values = model->value(b.critic_in);
      auto value_loss = ppo_value_loss(values, b.old_values, b.targets, b.active, clip, delta, clip_value);
      (0.5 * value_loss).backward();
      const auto want = grads(model->critic_parameters());
      kernels.critic_values(b.critic_in);
      const double got =
          kernels.value_loss(b.old_values, b.targets, b.active, clip_value ? clip : rl::kNoValueClip, delta, 0.5);
      kernels.critic_backward();
      EXPECT_NEAR(got, value_loss.item<double>(), 1e-5 * std::max(1.0, value_loss.item<double>())) << what;
      expect_close(grads(model->critic_parameters()), want, what);
    }
  }
}

// A2C's losses (a2c.cpp): -mean(A log pi(a)) - entropy_coef mean(H), and the squared error.
TEST_P(ActorCriticKernelsTest, PolicyGradientAndSquaredErrorMatchAutograd) {
  torch::manual_seed(11);
  nn::GroupActorCritic model(options(GetParam()));
  ActorCriticKernels kernels(model);
  const auto b = minibatch(model, 300, GetParam().masked);
  const double entropy_coef = 0.01;

  auto dist = model->policy(b.actor_in, b.mask);
  auto entropy = rl::masked_mean(dist.entropy(), b.active);
  auto policy_loss = -rl::masked_mean(b.advantages * dist.log_prob(b.actions), b.active);
  (policy_loss - entropy_coef * entropy).backward();
  const auto actor_want = grads(model->actor_parameters());
  const auto f = kernels.policy_gradient_forward(b.actor_in, b.mask, b.actions, b.advantages, b.active, entropy_coef);
  kernels.actor_backward();
  EXPECT_NEAR(f.policy_loss, policy_loss.item<double>(), 1e-5);
  EXPECT_NEAR(f.entropy, entropy.item<double>(), 1e-5);
  expect_close(grads(model->actor_parameters()), actor_want, "actor");

  auto values = model->value(b.critic_in);
  auto td = b.targets - values;
  auto value_loss = rl::masked_mean(td * td, b.active);
  value_loss.backward();
  const auto critic_want = grads(model->critic_parameters());
  const auto got_values = kernels.critic_values(b.critic_in);
  EXPECT_LE((got_values - values.detach().reshape({-1})).abs().max().item<double>(), 1e-5);
  const double got = 2.0 * kernels.value_loss({}, b.targets, b.active, rl::kNoValueClip, 0.0, 2.0);
  kernels.critic_backward();
  EXPECT_NEAR(got, value_loss.item<double>(), 1e-5 * std::max(1.0, value_loss.item<double>()));
  expect_close(grads(model->critic_parameters()), critic_want, "critic");
}

INSTANTIATE_TEST_SUITE_P(Variants, ActorCriticKernelsTest,
                         ::testing::Values(Variant{true, nn::Activation::kRelu, false},
                                           Variant{true, nn::Activation::kRelu, true},
                                           Variant{false, nn::Activation::kTanh, false},
                                           Variant{false, nn::Activation::kRelu, true}),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           const Variant& v = info.param;
                           return std::string(v.layer_norm ? "LayerNorm" : "NoNorm") +
                                  (v.activation == nn::Activation::kRelu ? "Relu" : "Tanh") + (v.masked ? "Masked" : "");
                         });

TEST(ActorCriticKernels, OnlyFeedForwardSharedDiscreteCpuNetworks) {
  const Variant v{true, nn::Activation::kRelu, false};
  auto recurrent = options(v);
  recurrent.recurrent = true;
  auto unshared = options(v);
  unshared.share_parameters = false;
  auto box = options(v);
  box.action_space = Space::box(-1.0f, 1.0f, {2});
  for (const auto& o : {recurrent, unshared, box}) {
    nn::GroupActorCritic model(o);
    EXPECT_FALSE(ActorCriticKernels::supports(model));
  }
  nn::GroupActorCritic model(options(v));
  model->to(torch::kFloat64);
  EXPECT_FALSE(ActorCriticKernels::supports(model));
}

}  // namespace
}  // namespace covey::algos
