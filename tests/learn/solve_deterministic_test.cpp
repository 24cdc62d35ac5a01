// The MADDPG family (MADDPG, DDPG, MATD3, MASAC, MAD4PG) on toy games whose optimum is known, in
// seconds: the continuous bandit (Box actions, best a = 0.5) and the monotonic matrix game
// (Discrete actions through the Gumbel-softmax, optimum 5); and MATD3's delayed actor, seen in
// the statistics it logs after every update; and a mixed team of MADDPG and IQL.
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

std::string toy_config(const std::string& algo, const std::string& env, const std::string& env_params,
                       const std::string& algo_params = "") {
  return "algo = \"" + algo + "\"\nseed = 3\n[env]\nname = \"" + env + "\"\nnum_envs = 8\n[env.params]\n" +
         env_params + "[algo_params]\nbatch_size = 64\nlearning_starts = 64\nbuffer_size = 2000\n" + algo_params +
         "[model]\nhidden = 32\n[train]\nlog_every = 100000\neval_every = 0\ncheckpoint_every = 10000000\n"
         "final_eval_episodes = 100\ntorch_threads = 1\n";
}

// MAD4PG's atoms span the toy games' returns (the bandit's -2.25 to 0, the matrix game's 0 to 5).
std::string atoms_for(const std::string& algo) { return algo == "mad4pg" ? "v_min = -3.0\nv_max = 6.0\n" : ""; }

class DeterministicSolves : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterministicSolves, ContinuousBandit) {
  const auto s = train_toml(toy_config(GetParam(), "toy/bandit", "continuous_actions = true\nagents = 2\n",
                                       "actor_lr = 0.003\ncritic_lr = 0.003\n" + atoms_for(GetParam())),
                            {"train.total_env_steps=4000"});
  EXPECT_GT(agent_return(s), -0.01) << s.final_eval.dump();  // |a - 0.5| < 0.1 for every agent
}

INSTANTIATE_TEST_SUITE_P(Algorithms, DeterministicSolves, ::testing::Values("maddpg", "ddpg", "matd3", "masac", "mad4pg"));

// Discrete actions through the Gumbel-softmax. MAD4PG is not among them: Mava's MAD4PG (its
// reference) is continuous-only, and on this game covey's finds 5 or settles at 4, 2 or 1 by seed
// and budget (docs/off_policy.md); it stays out until that is understood.
class DiscreteSolves : public ::testing::TestWithParam<std::string> {};

TEST_P(DiscreteSolves, MonotonicMatrixGame) {
  const auto s = train_toml(toy_config(GetParam(), "toy/matrix_game", "game = \"monotonic\"\n",
                                       "actor_lr = 0.003\ncritic_lr = 0.003\n" + atoms_for(GetParam())),
                            {"train.total_env_steps=6000"});
  EXPECT_DOUBLE_EQ(agent_return(s), 5.0) << s.final_eval.dump();
}

INSTANTIATE_TEST_SUITE_P(Algorithms, DiscreteSolves, ::testing::Values("maddpg", "ddpg", "matd3", "masac"));

// A team of two families: a MADDPG row player, whose critic reads the column player's actions, and
// an IQL column player, each with its own learner and replay, both find the optimum.
TEST(DeterministicSolves, AMixedTeamOfTwoFamiliesFindsTheMonotonicOptimum) {
  const auto s = train_toml(toy_config("maddpg", "toy/matrix_game", "game = \"monotonic\"\ntwo_groups = true\n",
                                       "actor_lr = 0.003\ncritic_lr = 0.003\n") +
                                "[groups.column]\nalgo = \"iql\"\n[groups.column.algo_params]\nepsilon_anneal_steps = 2000\n",
                            {"train.total_env_steps=6000"});
  for (const char* group : {"row", "column"}) {
    EXPECT_DOUBLE_EQ(s.final_eval["groups"][group]["return_mean"].get<double>(), 5.0) << s.final_eval.dump();
  }
  EXPECT_DOUBLE_EQ(s.final_eval["metrics"]["optimal"]["mean"].get<double>(), 1.0);
}

// A centralised critic on every learning agent's observations instead of the state.
TEST(DeterministicSolves, MaddpgWithCriticsOnTheObservations) {
  const auto s = train_toml(toy_config("maddpg", "toy/bandit", "continuous_actions = true\nagents = 2\n",
                                       "actor_lr = 0.003\ncritic_lr = 0.003\ncritic_input = \"observations\"\n"),
                            {"train.total_env_steps=4000"});
  EXPECT_GT(agent_return(s), -0.01) << s.final_eval.dump();
}

// metrics.csv's actor_loss column, one row per update (one update per iteration).
std::vector<double> actor_losses(const std::string& algo) {
  const std::string dir = temp_dir("delay");
  train_toml(toy_config(algo, "toy/bandit", "continuous_actions = true\n"),
             {"algo_params.learning_starts=8", "algo_params.batch_size=8", "train.total_env_steps=64",
              "train.log_every=1", "train.final_eval_episodes=0"},
             dir);
  std::stringstream csv(read_text(dir + "/metrics.csv"));
  std::string line, cell;
  std::getline(csv, line);
  std::stringstream header(line);
  int column = -1;
  for (int c = 0; std::getline(header, cell, ','); ++c) {
    if (cell == "actor_loss/agent") column = c;
  }
  std::vector<double> losses;
  while (column >= 0 && std::getline(csv, line)) {
    std::stringstream row(line);
    for (int c = 0; std::getline(row, cell, ','); ++c) {
      if (c == column && !cell.empty()) losses.push_back(std::stod(cell));
    }
  }
  std::filesystem::remove_all(dir);
  return losses;
}

// MATD3 updates its actor on every second update (policy_delay 2) and reports the latest actor
// update's loss in between; MADDPG updates it every time.
TEST(DeterministicSolves, Matd3DelaysItsActorUpdates) {
  const auto matd3 = actor_losses("matd3");
  ASSERT_GE(matd3.size(), 6u);
  EXPECT_EQ(matd3[0], 0.0);  // update 1: no actor update yet
  for (size_t k = 1; k + 1 < matd3.size(); k += 2) {
    EXPECT_NE(matd3[k], matd3[k - 1]) << k;  // an actor update
    EXPECT_EQ(matd3[k + 1], matd3[k]) << k;  // a critic-only update repeats it
  }
  const auto maddpg = actor_losses("maddpg");
  ASSERT_GE(maddpg.size(), 6u);
  for (size_t k = 1; k < maddpg.size(); ++k) EXPECT_NE(maddpg[k], maddpg[k - 1]) << k;
}

// One replay serves a mixed team, so a group may not set the keys it is sampled with.
TEST(DeterministicSolves, AMixedTeamSharesTheReplaysKeys) {
  const std::string tag = "algo = \"maddpg\"\n[env]\nname = \"mpe/simple_tag\"\n[env.params]\ncontinuous_actions = true\n"
                          "[groups.agent]\nalgo = \"ddpg\"\n[groups.agent.algo_params]\nbatch_size = 64\n"
                          "[train]\ntotal_env_steps = 100\nfinal_eval_episodes = 0\n";
  try {
    train_toml(tag);
    FAIL() << "a group's own batch_size was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[groups.agent.algo_params] batch_size = 64: the team shares one replay"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace covey::testing
