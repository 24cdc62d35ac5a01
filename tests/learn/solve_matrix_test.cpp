// The value-based learners on cooperative matrix games whose optimum is known, in seconds:
// every one finds the optimum of a monotonic game and of the two-step game; the climbing game and
// the non-monotonic game (payoffs 8 / -12 / 0) are expected failures for all three, documented
// here: IQL learns each agent's Q against the others' exploration, and VDN's sum and QMIX's
// monotonic mixer cannot represent a joint optimum that one agent's best reply alone does not
// reach (Son et al. 2019; Rashid et al. 2020, "Weighted QMIX"). Should one of them start solving
// these, the test says so and the documentation must change with it.
#include <gtest/gtest.h>

#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

std::string matrix_config(const std::string& algo, const std::string& env, const std::string& game) {
  return "algo = \"" + algo + "\"\nseed = 3\n[env]\nname = \"" + env + "\"\nnum_envs = 8\n" +
         (game.empty() ? "" : "[env.params]\ngame = \"" + game + "\"\n") +
         "[algo_params]\nbatch_size = 64\nlearning_starts = 64\nbuffer_size = 2000\nepsilon_anneal_steps = 2000\n"
         "target_update = 50\n[model]\nhidden = 32\n[train]\nlog_every = 100000\neval_every = 0\n"
         "checkpoint_every = 10000000\nfinal_eval_episodes = 100\ntorch_threads = 1\n";
}

class ValueBasedSolves : public ::testing::TestWithParam<std::string> {};

TEST_P(ValueBasedSolves, MonotonicMatrixGame) {
  const auto s = train_toml(matrix_config(GetParam(), "toy/matrix_game", "monotonic"), {"train.total_env_steps=6000"});
  EXPECT_DOUBLE_EQ(agent_return(s), 5.0) << s.final_eval.dump();
}

TEST_P(ValueBasedSolves, TwoStepMatrixGame) {
  const auto s = train_toml(matrix_config(GetParam(), "toy/two_step", ""), {"train.total_env_steps=8000"});
  EXPECT_DOUBLE_EQ(agent_return(s), 8.0) << s.final_eval.dump();
}

TEST_P(ValueBasedSolves, ClimbingGameIsAnExpectedFailure) {
  const auto s = train_toml(matrix_config(GetParam(), "toy/matrix_game", "climbing"), {"train.total_env_steps=6000"});
  EXPECT_LT(agent_return(s), 11.0) << GetParam() << " now finds the climbing game's optimum: " << s.final_eval.dump();
  EXPECT_GE(agent_return(s), 5.0) << "it should still settle on a safe joint action: " << s.final_eval.dump();
}

TEST_P(ValueBasedSolves, NonMonotonicGameIsAnExpectedFailure) {
  const auto s = train_toml(matrix_config(GetParam(), "toy/matrix_game", "non_monotonic"), {"train.total_env_steps=6000"});
  EXPECT_LT(agent_return(s), 8.0) << GetParam() << " now represents the non-monotonic game: " << s.final_eval.dump();
  EXPECT_DOUBLE_EQ(agent_return(s), 0.0) << "it should settle on the safe 0: " << s.final_eval.dump();
}

// A recurrent agent network (trained on whole episodes) carries the cue of step 1 to step 2 of
// toy/memory and resets between episodes; the feed-forward one can only guess (about 0.5).
TEST_P(ValueBasedSolves, RecurrentAgentRemembersTheCueMlpCannot) {
  const std::string toml = "algo = \"" + GetParam() +
                           "\"\nseed = 5\n[env]\nname = \"toy/memory\"\nnum_envs = 32\n[algo_params]\nbatch_size = 64\n"
                           "learning_starts = 64\nbuffer_size = 4000\nepsilon_anneal_steps = 5000\ntarget_update = 50\n"
                           "[model]\nhidden = 32\n[train]\ntotal_env_steps = 20000\nlog_every = 5000\neval_every = 0\n"
                           "checkpoint_every = 10000000\nfinal_eval_episodes = 200\ntorch_threads = 1\n";
  const auto recurrent = train_toml(toml, {"model.recurrent=true"});
  EXPECT_DOUBLE_EQ(agent_return(recurrent), 1.0) << recurrent.final_eval.dump();
  const auto mlp = train_toml(toml);
  EXPECT_LT(agent_return(mlp), 0.6) << mlp.final_eval.dump();
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ValueBasedSolves, ::testing::Values("iql", "vdn", "qmix"));

// Where a recurrent agent cannot be trained, the run is refused before it starts, saying why: the
// MADDPG family has no recurrent networks, and episodes are trained with 1-step targets.
TEST(RecurrentAgents, AreRefusedWhereTheyCannotTrain) {
  const std::string toml = "[env]\nname = \"mpe/simple_spread\"\nnum_envs = 2\n[model]\nrecurrent = true\n"
                           "[train]\ntotal_env_steps = 100\n";
  auto message = [&](const std::vector<std::string>& overrides) { return train_input_error(toml, overrides); };
  EXPECT_NE(message({"algo=maddpg"}).find("the MADDPG family's actors and critics are feed-forward"),
            std::string::npos);
  EXPECT_NE(message({"algo=qmix", "algo_params.n_step=3"}).find("algo_params.n_step must be 1 (it is 3)"),
            std::string::npos);
}

}  // namespace
}  // namespace covey::testing
