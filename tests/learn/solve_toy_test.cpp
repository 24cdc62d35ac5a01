// Every on-policy algorithm solves problems whose optimum is known, in seconds: a two-armed
// bandit (Discrete and Box actions) and the cooperative two-step matrix game (optimum 8, a safe
// 7 that independent greedy learners get stuck on).
#include <gtest/gtest.h>

#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

class SolvesToy : public ::testing::TestWithParam<std::string> {};

std::string config(const std::string& algo, const std::string& env, const std::string& extra) {
  return "algo = \"" + algo + "\"\nseed = 3\n[env]\nname = \"" + env + "\"\nnum_envs = 32\n" + extra +
         "\n[model]\nhidden = 32\n[train]\nlog_every = 1000\neval_every = 0\ncheckpoint_every = 1000000\n"
         "final_eval_episodes = 100\ntorch_threads = 1\n";
}

TEST_P(SolvesToy, DiscreteBandit) {
  const auto s = train_toml(config(GetParam(), "toy/bandit", "[env.params]\nagents = 2"),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=8000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003"});
  EXPECT_DOUBLE_EQ(agent_return(s), 1.0) << s.final_eval.dump();
}

TEST_P(SolvesToy, BoxBandit) {
  const auto s = train_toml(config(GetParam(), "toy/bandit", "[env.params]\ncontinuous_actions = true"),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=20000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003"});
  EXPECT_GT(agent_return(s), -0.01) << s.final_eval.dump();  // |a - 0.5| < 0.1
}

TEST_P(SolvesToy, TwoStepMatrixGame) {
  const auto s = train_toml(config(GetParam(), "toy/two_step", ""),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=30000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003"});
  EXPECT_DOUBLE_EQ(agent_return(s), 8.0) << s.final_eval.dump();
}

INSTANTIATE_TEST_SUITE_P(Algorithms, SolvesToy, ::testing::Values("ippo", "mappo", "ia2c", "maa2c"));

// COMA (Discrete actions only) on the same bandit and two-step game, and the monotonic matrix
// game the value-based learners solve (tests/learn/solve_matrix_test.cpp).
TEST(ComaSolvesToy, DiscreteBandit) {
  const auto s = train_toml(config("coma", "toy/bandit", "[env.params]\nagents = 2"),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=8000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003"});
  EXPECT_DOUBLE_EQ(agent_return(s), 1.0) << s.final_eval.dump();
}

// With the reference's entropy_coef 0.01 agent_0 commits to the safe 7 before the 2B branch is
// learned (seeds 3, 4, 5 alike); an entropy bonus of 0.2 keeps 2B visited until it pays 8.
TEST(ComaSolvesToy, TwoStepMatrixGame) {
  const auto s = train_toml(config("coma", "toy/two_step", ""),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=30000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003", "algo_params.entropy_coef=0.2"});
  EXPECT_DOUBLE_EQ(agent_return(s), 8.0) << s.final_eval.dump();
}

TEST(ComaSolvesToy, MonotonicMatrixGame) {
  const auto s = train_toml(config("coma", "toy/matrix_game", "[env.params]\ngame = \"monotonic\""),
                            {"algo_params.rollout_steps=4", "train.total_env_steps=20000", "algo_params.lr=0.003",
                             "algo_params.critic_lr=0.003"});
  EXPECT_DOUBLE_EQ(agent_return(s), 5.0) << s.final_eval.dump();
}

}  // namespace
}  // namespace covey::testing

namespace covey::testing {
namespace {

// A recurrent policy carries the cue of step 1 to step 2 and resets between episodes; an MLP
// cannot do better than guessing (0.5).
class RemembersCue : public ::testing::TestWithParam<std::string> {};

TEST_P(RemembersCue, RecurrentPolicySolvesMemoryTaskMlpCannot) {
  const std::string base = "algo = \"" + GetParam() +
                           "\"\nseed = 5\n[env]\nname = \"toy/memory\"\nnum_envs = 32\n[model]\nhidden = 32\n"
                           "[train]\ntotal_env_steps = 40000\nlog_every = 10000\neval_every = 0\n"
                           "final_eval_episodes = 200\ntorch_threads = 1\n";
  const std::vector<std::string> fast = {"algo_params.rollout_steps=4", "algo_params.lr=0.003",
                                         "algo_params.critic_lr=0.003"};
  auto recurrent = fast;
  recurrent.push_back("model.recurrent=true");
  if (GetParam() == "mappo") {
    recurrent.push_back("algo_params.chunk_length=2");
    recurrent.push_back("algo_params.epochs=5");
  }
  const auto with_gru = train_toml(base, recurrent);
  EXPECT_GT(with_gru.final_eval["metrics"]["correct"]["mean"].get<double>(), 0.95) << with_gru.final_eval.dump();
  const auto mlp = train_toml(base, fast);
  EXPECT_LT(mlp.final_eval["metrics"]["correct"]["mean"].get<double>(), 0.7) << mlp.final_eval.dump();
}

INSTANTIATE_TEST_SUITE_P(Algorithms, RemembersCue, ::testing::Values("mappo", "ia2c"));

}  // namespace
}  // namespace covey::testing
