// The deterministic-policy pieces (covey/rl/deterministic_policy.h, covey/nn/q_critic.h, the
// bounded actor of covey/nn/actor_critic.h) on hand-built tensors: the straight-through
// Gumbel-softmax, exploration and TD3's target smoothing inside their bounds, twin critics.
#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/nn/actor_critic.h"
#include "covey/nn/q_critic.h"
#include "covey/rl/deterministic_policy.h"
#include "covey/rl/distributional.h"
#include "covey/rl/soft_actor_critic.h"

namespace covey::rl {
namespace {

// Forward: one-hot draws distributed as softmax(logits). Backward: the gradient of the relaxed
// sample softmax(logits + g) with the same Gumbel noise g, not of the one-hot (which has none).
TEST(DeterministicPolicy, StraightThroughGumbelSoftmaxIsOneHotForwardAndSoftBackward) {
  const auto base = torch::tensor({{1.0f, 0.0f, -1.0f, 0.5f}});
  auto logits = base.expand({4000, 4}).clone().requires_grad_(true);
  torch::manual_seed(7);
  auto y = gumbel_softmax_hard(logits, 1.0);
  EXPECT_TRUE(((y == 0) | (y == 1)).all().item<bool>());
  EXPECT_TRUE(y.sum(-1).eq(1).all().item<bool>());
  const auto frequency = y.detach().mean(0);
  const auto probs = torch::softmax(base, -1)[0];
  for (int64_t a = 0; a < 4; ++a) EXPECT_NEAR(frequency[a].item<float>(), probs[a].item<float>(), 0.03) << a;

  const auto weights = torch::arange(4, torch::kFloat32).expand({4000, 4});
  (y * weights).sum().backward();
  const auto straight_through = logits.grad().clone();
  // The same draws of U, reproduced from the same seed.
  auto relaxed_logits = base.expand({4000, 4}).clone().requires_grad_(true);
  torch::manual_seed(7);
  auto u = torch::rand_like(relaxed_logits).clamp(1e-10, 1.0 - 1e-7);
  auto soft = torch::softmax(relaxed_logits - torch::log(-torch::log(u)), -1);
  (soft * weights).sum().backward();
  EXPECT_TRUE(torch::allclose(straight_through, relaxed_logits.grad(), 1e-5, 1e-6));
  EXPECT_GT(straight_through.abs().sum().item<float>(), 0.0f);
}

TEST(DeterministicPolicy, GreedyOneHotMarksTheArgmax) {
  const auto y = greedy_one_hot(torch::tensor({{0.1f, 3.0f, -2.0f}, {5.0f, 1.0f, 4.0f}}));
  EXPECT_TRUE(torch::equal(y, torch::tensor({{0.0f, 1.0f, 0.0f}, {1.0f, 0.0f, 0.0f}})));
}

// Box(-1, 3) in dimension 0 (half-range 2), Box(0, 1) in dimension 1 (half-range 0.5).
Space two_dim_box() { return Space::box(std::vector<float>{-1.0f, 0.0f}, std::vector<float>{3.0f, 1.0f}, {2}); }

TEST(DeterministicPolicy, GaussianExplorationScalesByHalfTheRangeAndStaysInTheBox) {
  torch::manual_seed(3);
  const auto mean = torch::tensor({{1.0f, 0.5f}}).expand({20000, 2}).contiguous();
  const BoxBounds box = box_bounds(two_dim_box(), mean);
  const auto a = gaussian_exploration(mean, box, 0.1);
  EXPECT_NEAR(a.select(1, 0).std().item<float>(), 0.2, 0.01);   // 0.1 x half-range 2
  EXPECT_NEAR(a.select(1, 1).std().item<float>(), 0.05, 0.003);  // 0.1 x half-range 0.5
  const auto wide = gaussian_exploration(mean, box, 5.0);
  EXPECT_TRUE((wide.select(1, 0) >= -1).all().item<bool>() && (wide.select(1, 0) <= 3).all().item<bool>());
  EXPECT_TRUE((wide.select(1, 1) >= 0).all().item<bool>() && (wide.select(1, 1) <= 1).all().item<bool>());
  EXPECT_TRUE((wide.select(1, 0) == 3).any().item<bool>());  // clipped, not resampled
}

TEST(DeterministicPolicy, TargetSmoothingNoiseIsClippedBeforeTheBounds) {
  torch::manual_seed(4);
  const auto mean = torch::tensor({{1.0f, 0.9f}}).expand({20000, 2}).contiguous();
  const BoxBounds box = box_bounds(two_dim_box(), mean);
  const auto a = smoothed_target_actions(mean, box, 10.0, 0.25);  // noise far wider than its clip
  const auto d0 = a.select(1, 0) - 1.0f;
  EXPECT_LE(d0.abs().max().item<float>(), 0.5f + 1e-6f);  // 0.25 x half-range 2
  EXPECT_NEAR(d0.max().item<float>(), 0.5f, 1e-6);        // the clip is reached
  const auto a1 = a.select(1, 1);
  EXPECT_LE(a1.max().item<float>(), 1.0f);                 // 0.9 + 0.125 is past the bound
  EXPECT_GE(a1.min().item<float>(), 0.9f - 0.125f - 1e-6f);
  EXPECT_TRUE(torch::equal(smoothed_target_actions(mean, box, 0.0, 0.5), mean));
}

TEST(DeterministicPolicy, ABoundedActorActsInsideItsBox) {
  nn::ActorCriticOptions o;
  o.num_agents = 2;
  o.obs_size = 3;
  o.action_space = two_dim_box();
  o.critic = false;
  o.bounded = true;
  o.hidden = 8;
  nn::GroupActorCritic actor(o);
  const auto y = actor->actor_output(actor->actor_input(torch::randn({64, 2, 3}) * 100.0));
  EXPECT_TRUE((y.select(-1, 0) >= -1).all().item<bool>() && (y.select(-1, 0) <= 3).all().item<bool>());
  EXPECT_TRUE((y.select(-1, 1) >= 0).all().item<bool>() && (y.select(-1, 1) <= 1).all().item<bool>());
  // The mode a deployed policy acts with is the same bounded action.
  const auto obs = torch::randn({5, 2, 3});
  EXPECT_TRUE(torch::allclose(actor->policy(actor->actor_input(obs)).mode(), actor->actor_output(actor->actor_input(obs))));
  // The JSON of a checkpoint carries it.
  EXPECT_TRUE(nn::options_from_json(nn::options_to_json(o), "model").bounded);
}

// Twin critics are two networks: their outputs differ, and each head's gradient reaches only
// its own parameters. Without shared parameters each agent's row goes through its own copy.
TEST(DeterministicPolicy, TwinCriticHeadsAreIndependentNetworks) {
  nn::QCriticOptions o;
  o.num_agents = 3;
  o.in = 4;
  o.hidden = 8;
  o.heads = 2;
  nn::QCritic critic(o);
  const auto x = torch::randn({10, 3, 4});
  const auto q = critic->forward(x);
  ASSERT_EQ(q.sizes(), (std::vector<int64_t>{10, 3, 2}));
  EXPECT_FALSE(torch::allclose(q.select(-1, 0), q.select(-1, 1)));
  q.select(-1, 0).sum().backward();
  for (const auto& p : critic->named_parameters()) {
    const bool first = p.key().rfind("q0.", 0) == 0;
    EXPECT_EQ(p.value().grad().defined() && p.value().grad().abs().sum().item<float>() > 0, first) << p.key();
  }
  o.share_parameters = false;
  o.heads = 1;
  nn::QCritic own(o);
  auto same_rows = torch::randn({1, 1, 4}).expand({2, 3, 4}).contiguous();
  const auto per_agent = own->forward(same_rows);
  EXPECT_FALSE(torch::allclose(per_agent.select(1, 0), per_agent.select(1, 1)));  // different copies
}

// The squashed Gaussian's log-probability against a hand computation of one draw: the Gaussian's
// density at u, the tanh's Jacobian and the Box's scale.
TEST(SoftActorCritic, TanhGaussianLogProbabilityByHand) {
  const BoxBounds box{torch::tensor({-1.0f, 0.0f}), torch::tensor({3.0f, 1.0f})};
  const auto mean = torch::tensor({{0.3f, -0.2f}});
  const auto log_std = torch::tensor({{-0.5f, 0.1f}});
  torch::manual_seed(9);
  const PolicySample s = tanh_gaussian_sample(mean, log_std, box);
  torch::manual_seed(9);
  const auto eps = torch::randn_like(mean);
  double expected = 0;
  for (int d = 0; d < 2; ++d) {
    const double sd = std::exp(log_std[0][d].item<double>());
    const double u = mean[0][d].item<double>() + sd * eps[0][d].item<double>();
    const double half = d == 0 ? 2.0 : 0.5, low = d == 0 ? -1.0 : 0.0;
    EXPECT_NEAR(s.action[0][d].item<double>(), low + half * (std::tanh(u) + 1.0), 1e-5);
    const double z = (u - mean[0][d].item<double>()) / sd;
    expected += -0.5 * z * z - std::log(sd) - 0.5 * std::log(2.0 * M_PI) - std::log(1.0 - std::tanh(u) * std::tanh(u) + 1e-6) -
                std::log(half);
  }
  EXPECT_NEAR(s.log_prob[0].item<double>(), expected, 1e-4);
}

// A Discrete draw's log-probability is that of the one-hot action under softmax(logits).
TEST(SoftActorCritic, GumbelSampleLogProbabilityIsTheChosenActions) {
  const auto logits = torch::tensor({{2.0f, 0.0f, -1.0f}}).expand({50, 3}).contiguous();
  const PolicySample s = gumbel_softmax_sample(logits);
  const auto chosen = s.action.argmax(-1);
  const auto log_p = torch::log_softmax(logits, -1).gather(-1, chosen.unsqueeze(-1)).squeeze(-1);
  EXPECT_TRUE(torch::allclose(s.log_prob, log_p));
}

// The temperature rises while the policy is more certain than the target entropy, falls when less.
TEST(SoftActorCritic, TheTemperatureMovesTowardsTheTargetEntropy) {
  const auto active = torch::ones({4});
  for (const double entropy : {0.2, 3.0}) {  // the target is 1.0
    auto log_alpha = torch::zeros({1}).requires_grad_(true);
    temperature_loss(log_alpha, torch::full({4}, -entropy), active, 1.0).backward();
    const double step = -log_alpha.grad().item<double>();  // a gradient-descent step's direction
    if (entropy < 1.0) {
      EXPECT_GT(step, 0.0) << "entropy " << entropy << " below the target: alpha must grow";
    } else {
      EXPECT_LT(step, 0.0) << "entropy " << entropy << " above the target: alpha must shrink";
    }
  }
  EXPECT_DOUBLE_EQ(target_entropy(true, 5), 0.5 * std::log(5.0));
  EXPECT_DOUBLE_EQ(target_entropy(false, 5), -5.0);
}

// D4PG's projection against a hand computation. Atoms -2, -1, 0, 1, 2 (dz = 1); the next
// distribution has mass 0.5 on 0 and 0.5 on 2; G = 0.5, d = 0.5 moves them to 0.5 and 1.5, which
// split evenly between their neighbours: 0.25 on each of 0, 1 (from 0.5) and 1, 2 (from 1.5).
TEST(Distributional, ProjectionSplitsEachMovedAtomBetweenItsNeighbours) {
  const auto next = torch::tensor({{0.0f, 0.0f, 0.5f, 0.0f, 0.5f}});
  const auto m = categorical_projection(next, torch::tensor({0.5f}), torch::tensor({0.5f}), -2.0, 2.0);
  EXPECT_TRUE(torch::allclose(m, torch::tensor({{0.0f, 0.0f, 0.25f, 0.5f, 0.25f}}))) << m;
  // A termination (d = 0) puts everything on G, here exactly on an atom; past v_max it clamps.
  const auto uniform = torch::full({1, 5}, 0.2f);
  EXPECT_TRUE(torch::allclose(categorical_projection(uniform, torch::tensor({1.0f}), torch::tensor({0.0f}), -2.0, 2.0),
                              torch::tensor({{0.0f, 0.0f, 0.0f, 1.0f, 0.0f}})));
  EXPECT_TRUE(torch::allclose(categorical_projection(uniform, torch::tensor({7.0f}), torch::tensor({0.9f}), -2.0, 2.0),
                              torch::tensor({{0.0f, 0.0f, 0.0f, 0.0f, 1.0f}})));
  // Mass is kept, and the mean moves as G + d * mean.
  const auto probs = torch::softmax(torch::randn({20, 5}), -1);
  const auto g = torch::rand({20}) - 0.5, d = torch::rand({20}) * 0.5;
  const auto projected = categorical_projection(probs, g, d, -2.0, 2.0);
  EXPECT_TRUE(torch::allclose(projected.sum(-1), torch::ones({20}), 1e-5, 1e-5));
  const auto z = atom_support(-2.0, 2.0, 5, probs);
  EXPECT_TRUE(torch::allclose((projected * z).sum(-1), g + d * (probs * z).sum(-1), 1e-4, 1e-5));
  EXPECT_NEAR(distribution_mean(torch::log(next), z)[0].item<float>(), 1.0, 1e-5);
}

}  // namespace
}  // namespace covey::rl
