// Run configurations: defaults, overrides, the resolved TOML, and every kind of bad input.
#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/train/config.h"

namespace covey::train {
namespace {

const char* kMinimal = "algo = \"mappo\"\n[env]\nname = \"mpe/simple_spread\"\n";

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_run_config(toml, "bad.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunConfig, DefaultsAndOverrides) {
  const auto c = parse_run_config(kMinimal, "c.toml",
                                  {"algo_params.lr=1e-3", "train.total_env_steps=1e6", "env.num_envs=16", "seed=5",
                                   "env.params.N=4", "model.activation=tanh", "groups.agent.policy=learn"});
  EXPECT_EQ(c.algo, "mappo");
  EXPECT_EQ(c.seed, 5u);
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("lr"), 1e-3);
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("critic_lr"), 5e-4);  // the reference default
  EXPECT_EQ(c.train.get_int("total_env_steps"), 1000000);
  EXPECT_EQ(c.env.get_int("num_envs"), 16);
  EXPECT_EQ(c.env_params.at("N"), "4");
  EXPECT_EQ(c.model.get_choice("activation"), "tanh");
  EXPECT_TRUE(std::isnan(c.train.get_double("stop_at_return")));
  EXPECT_EQ(c.group_policy.at("agent"), "learn");
}

TEST(RunConfig, ResolvedTomlReadsBackToTheSameConfig) {
  const auto c = parse_run_config(kMinimal, "c.toml", {"algo_params.lr=0.00123", "train.stop_at_return=-12.5"});
  const auto again = parse_run_config(c.to_toml(), "resolved.toml");
  EXPECT_EQ(again.to_toml(), c.to_toml());
  EXPECT_DOUBLE_EQ(again.algo_params.get_double("lr"), 0.00123);
  EXPECT_DOUBLE_EQ(again.train.get_double("stop_at_return"), -12.5);
  EXPECT_NE(c.to_toml().find("local_ratio = 0.5"), std::string::npos) << c.to_toml();
}

TEST(RunConfig, FixedPoliciesForGroups) {
  const auto c = parse_run_config("algo = \"ippo\"\n[env]\nname = \"mpe/simple_tag\"\n[groups.agent]\npolicy = \"random\"\n",
                                  "tag.toml");
  EXPECT_EQ(c.group_policy.at("agent"), "random");
  EXPECT_EQ(c.group_policy.at("adversary"), "learn");
}

TEST(RunConfig, BadInputNamesTheFileKeyAndValue) {
  EXPECT_NE(error_of("algo = \"mappo\"\n[env]\nname = \"mpe/simple_spread\"\n[algo_params]\nlrr = 0.1\n")
                .find("bad.toml [algo_params] (mappo): unknown parameter 'lrr' (did you mean 'lr'?)"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"train.eval_evry=5"}).find("did you mean 'eval_every'"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"algo_params.clip=-1"}).find("clip=-1 is out of range"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"algo_params.epochs=2.5"}).find("epochs=2.5 is not an integer"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"model.activation=gelu"}).find("is not one of relu|tanh"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"algo=mapo"}).find("unknown algorithm 'mapo' (did you mean 'mappo'?)"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"env.name=mpe/simple_sprad"}).find("mpe/simple_spread"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"env.params.N=0"}).find("N=0 is out of range"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"groups.agnt.policy=random"}).find("no group 'agnt' (did you mean 'agent'?)"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"groups.agent.policy=random"}).find("no group has policy = \"learn\""),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"seeed=1"}).find("unknown key 'seeed' (did you mean 'seed'?)"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"seed=-1"}).find("seed must be a non-negative integer"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"nonsense"}).find("must have the form section.key=value"), std::string::npos);
  EXPECT_NE(error_of("[env]\nname = \"mpe/simple_spread\"\n").find("missing key 'algo'"), std::string::npos);
  EXPECT_NE(error_of("algo = \"mappo\"\n").find("missing section [env]"), std::string::npos);
  EXPECT_NE(error_of("algo = \"mappo\"\n[env\nname = 1").find("bad.toml:2:"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"train.log_every=[1,2]"}).find("log_every=[1,2] is not an integer"), std::string::npos);
  EXPECT_NE(error_of(std::string(kMinimal) + "[train]\nlog_every = [1, 2]\n").find("'log_every' must be a single value"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"name=a/b"}).find("name 'a/b'"), std::string::npos);
}

}  // namespace
}  // namespace covey::train
