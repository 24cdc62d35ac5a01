// PPO's adaptive KL penalty (algo_params.kl_coef, RLlib's PPO): the divergences it is built on,
// against values worked by hand, and the rule that adapts its weight, read back from a run's rows.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/nn/distributions.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

using nn::ActionDistribution;

TEST(KlDivergence, GaussianAgainstTheClosedForm) {
  // KL(N(0, 1) || N(1, 2^2)) = log 2 + (1 + 1) / 8 - 1/2; a second dimension equal in both adds 0.
  auto p = ActionDistribution::gaussian(torch::tensor({{0.0, 3.0}}), torch::tensor({0.0, -1.0}));
  auto q = ActionDistribution::gaussian(torch::tensor({{1.0, 3.0}}), torch::tensor({std::log(2.0), -1.0}));
  EXPECT_NEAR(p.kl(q).item<double>(), std::log(2.0) + 0.25 - 0.5, 1e-6);
  EXPECT_NEAR(p.kl(p).item<double>(), 0.0, 1e-6);
  // Not symmetric: KL(q || p) = -log 2 + (4 + 1) / 2 - 1/2.
  EXPECT_NEAR(q.kl(p).item<double>(), -std::log(2.0) + 2.5 - 0.5, 1e-6);
}

TEST(KlDivergence, CategoricalIgnoresIllegalActions) {
  const auto mask = torch::tensor({{1.0, 1.0, 0.0}});
  auto p = ActionDistribution::categorical(torch::log(torch::tensor({{0.5, 0.5, 0.9}})), mask);
  auto q = ActionDistribution::categorical(torch::log(torch::tensor({{0.25, 0.75, 0.1}})), mask);
  EXPECT_NEAR(p.kl(q).item<double>(), 0.5 * std::log(2.0) + 0.5 * std::log(2.0 / 3.0), 1e-6);
}

TEST(KlDivergence, ParametersRebuildTheDistribution) {
  auto g = ActionDistribution::gaussian(torch::tensor({{0.3, -0.2}, {1.0, 0.5}}), torch::tensor({-0.5, 0.1}));
  auto back = ActionDistribution::from_parameters(g.parameters(), false);
  const auto action = torch::tensor({{0.0, 0.0}, {2.0, -1.0}});
  EXPECT_TRUE(torch::allclose(back.log_prob(action), g.log_prob(action)));
  EXPECT_TRUE(torch::allclose(back.entropy(), g.entropy()));
  auto c = ActionDistribution::categorical(torch::tensor({{0.1, 2.0, -1.0}}));
  auto c_back = ActionDistribution::from_parameters(c.parameters(), true);
  EXPECT_TRUE(torch::allclose(c_back.probs(), c.probs()));
}

const char* kSpread = R"(
name = "kl"
seed = 4
algo = "ippo"
[env]
name = "mpe/simple_spread"
num_envs = 8
[env.params]
continuous_actions = true
[algo_params]
rollout_steps = 25
epochs = 3
minibatches = 2
lr = 0.003
kl_coef = 0.2
kl_target = 0.007
[model]
hidden = 16
[train]
total_env_steps = 6000
log_every = 200
eval_every = 0
final_eval_episodes = 0
torch_threads = 1
)";

// The column `name` of the run's metrics.csv, as numbers.
std::vector<double> numbers(const std::string& run, const std::string& name) {
  std::vector<double> out;
  for (const auto& cell : metrics_column(run, name)) out.push_back(std::stod(cell));
  return out;
}

TEST(KlPenalty, WeightFollowsRllibsRuleUpdateByUpdate) {
  const std::string run = temp_dir("kl");
  train_toml(kSpread, {}, run);
  const auto kl = numbers(run, "kl/agent"), beta = numbers(run, "kl_coef/agent");
  ASSERT_EQ(kl.size(), 30u);  // one row per update of 8 x 25 env-steps
  ASSERT_EQ(beta.size(), kl.size());
  EXPECT_DOUBLE_EQ(beta[0], 0.2);
  int raised = 0, lowered = 0;
  for (size_t t = 0; t + 1 < kl.size(); ++t) {
    const double factor = kl[t] > 0.014 ? 1.5 : kl[t] < 0.0035 ? 0.5 : 1.0;
    EXPECT_NEAR(beta[t + 1], beta[t] * factor, 1e-7 * beta[t]) << "update " << t << ", kl " << kl[t];
    raised += factor > 1.0;
    lowered += factor < 1.0;
  }
  // The run meets both sides of the rule, so the test sees each branch act.
  EXPECT_GT(raised, 0);
  EXPECT_GT(lowered, 0);
  std::filesystem::remove_all(run);
}

TEST(KlPenalty, ZeroTargetIsAnInputError) {
  EXPECT_NE(train_input_error(kSpread, {"algo_params.kl_target=0"}).find("kl_target"), std::string::npos);
}

}  // namespace
}  // namespace covey::testing
