// A group that acts by a policy another run learned ([groups.<g>] policy = "checkpoint:<path>",
// covey/policy/fixed_policy.h): it acts as that run's greedy policy does, a run trains and resumes
// beside it, its checkpoints load again, and a path or network that does not fit is refused.
#include <filesystem>

#include <gtest/gtest.h>

#include "covey/config/run_config.h"
#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/policy/acting.h"
#include "covey/policy/fixed_policy.h"
#include "covey/policy/policy.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

// simple_tag, briefly: the prey learns against random pursuers, and its network is what the
// other runs load.
std::string tag_config(const std::string& algo, const std::string& extra = "") {
  return "name = \"tag\"\nseed = 4\nalgo = \"" + algo +
         "\"\n[env]\nname = \"mpe/simple_tag\"\nnum_envs = 4\n[model]\nhidden = 16\n[train]\ntotal_env_steps = 1000\n"
         "eval_every = 0\ncheckpoint_every = 500\nfinal_eval_episodes = 20\ntorch_threads = 1\n" +
         extra;
}

class FixedPolicy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    prey_run_ = temp_dir("prey");
    train_toml(tag_config("ippo", "[groups.adversary]\npolicy = \"random\"\n"), {}, prey_run_);
  }
  static void TearDownTestSuite() { fs::remove_all(prey_run_); }
  static std::string prey_run_;
};
std::string FixedPolicy::prey_run_;

TEST_F(FixedPolicy, ACheckpointGroupActsAsThatRunsGreedyPolicy) {
  const EnvFactory factory("mpe/simple_tag", {});
  const int agent = 1;
  ASSERT_EQ(factory.spec().groups[agent].name, "agent");
  const auto fixed = policy::make_fixed_policy("checkpoint:" + prey_run_, "mpe/simple_tag", factory.spec().groups[agent]);
  EXPECT_EQ(fixed->name(), "checkpoint:" + prey_run_);
  const policy::Policy loaded = policy::Policy::load(prey_run_);
  VectorEnv env(factory, 3, 9);
  std::vector<FastRandom> rngs(3);
  for (int t = 0; t < 30; ++t) {
    const auto expected = loaded.act(agent, policy::obs_tensor(env, agent, torch::kCPU));
    fixed->act(env, agent, rngs);
    const auto written =
        torch::from_blob(env.discrete_actions(agent), {3, 1}, torch::kInt32).to(torch::kInt64).clone();
    ASSERT_TRUE(torch::equal(written, expected)) << "step " << t;
    policy::write_actions(env, 0, torch::zeros({3, 3}, torch::kInt64));
    env.step();
  }
}

// The pursuers learn against the loaded prey; the run resumes with it and its checkpoint loads
// again (its policy.json names the prey's path).
TEST_F(FixedPolicy, ARunLearnsBesideALoadedGroupAndResumes) {
  const std::string dir = temp_dir("against");
  const std::string toml = tag_config("ippo", "[groups.agent]\npolicy = \"checkpoint:" + prey_run_ + "\"\n");
  train_toml(toml, {"train.total_env_steps=500"}, dir);
  train::TrainOptions options;
  options.run_dir = dir;
  options.resume = true;
  const auto summary = train::train(train::load_resume_config(dir, {"train.total_env_steps=1000"}), options);
  EXPECT_EQ(summary.final_eval["env_steps"].get<int64_t>(), 1000);
  EXPECT_TRUE(summary.final_eval["groups"].contains("agent"));
  const policy::Policy again = policy::Policy::load(dir);
  EXPECT_TRUE(again.learned(0));
  EXPECT_FALSE(again.learned(1));
  EXPECT_EQ(again.actors().size(), 2u);
  fs::remove_all(dir);
}

TEST_F(FixedPolicy, APathOrNetworkThatDoesNotFitIsRefused) {
  try {
    config::parse_run_config(tag_config("ippo", "[groups.agent]\npolicy = \"checkpoint:/no/such/run\"\n"), "bad.toml");
    FAIL() << "a missing path was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml [groups.agent]: policy = \"checkpoint:/no/such/run\": '/no/such/run' "
                                         "is not a directory"),
              std::string::npos)
        << e.what();
  }
  const EnvFactory tag("mpe/simple_tag", {}), spread("mpe/simple_spread", {});
  // A group the run did not learn, and the prey's network for another env's group.
  try {
    policy::make_fixed_policy("checkpoint:" + prey_run_, "mpe/simple_tag", tag.spec().groups[0]);
    FAIL() << "the random pursuers were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did not learn group adversary"), std::string::npos) << e.what();
  }
  try {
    policy::make_fixed_policy("checkpoint:" + prey_run_, "mpe/simple_spread", spread.spec().groups[0]);
    FAIL() << "simple_spread's group was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace covey::testing
