// Run configurations: defaults, overrides, the resolved TOML, and every kind of bad input.
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "covey/algos/registry.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/env/scripted_policy.h"
#include "covey/config/run_config.h"
#include "tests/test_support.h"

namespace covey::config {
namespace {

const char* kMinimal = "algo = \"mappo\"\n[env]\nname = \"mpe/simple_spread\"\n";

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {},
                     ConfigOrigin origin = ConfigOrigin::kWritten) {
  try {
    parse_run_config(toml, "bad.toml", overrides, origin);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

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
                .find("bad.toml: algorithm mappo does not read algo_params.lrr (did you mean 'lr'?)"),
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

// No key is silently without effect: every key some algorithm reads, given to an algorithm that
// does not read it, is refused, naming the key (section.key) and the algorithm.
TEST(RunConfig, EveryAlgorithmRefusesEveryKeyItDoesNotRead) {
  const auto& registry = algos::algorithm_registry();
  for (const char* section : {"algo_params", "model"}) {
    std::map<std::string, std::string> keys;  // every key of the section some algorithm reads, a valid value
    for (const auto& e : registry) {
      for (const auto& d : std::string(section) == "model" ? e.model_params : e.params) {
        keys.emplace(d.name, d.type == ParamDef::Type::kText ? "\"x\"" : d.default_string());
      }
    }
    for (const auto& e : registry) {
      const auto& defs = std::string(section) == "model" ? e.model_params : e.params;
      for (const auto& [key, value] : keys) {
        const std::string set = std::string(section) + "." + key + "=" + value;
        const bool reads = std::any_of(defs.begin(), defs.end(), [&](const ParamDef& d) { return d.name == key; });
        const std::string error = error_of(kMinimal, {"algo=" + e.name, set});
        if (reads) {
          EXPECT_EQ(error, "(no error)") << e.name << " " << set;
        } else {
          EXPECT_TRUE(contains(error, "algorithm " + e.name + " does not read " + section + "." + key)) << error;
        }
      }
    }
  }
}

TEST(RunConfig, ARefusedKeySaysWhereItIsRead) {
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=dial", "model.layers=3"}),
                       "algorithm dial does not read model.layers (read by coma, ddpg, ia2c, ippo, iql, maa2c, mad4pg, "
                       "maddpg, mappo, masac, matd3, qmix, vdn); its [model] keys: fc, hidden, share_parameters"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=mappo", "algo_params.hidden=8"}),
                       "does not read algo_params.hidden (it reads model.hidden)"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=dial", "algo_params.hidden=8"}),
                       "does not read algo_params.hidden (renamed: it is model.hidden now)"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=dial", "algo_params.update_epochs=2"}),
                       "does not read algo_params.update_epochs (renamed: it is algo_params.epochs now)"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=ippo", "model.critic_agent_id=false"}),
                       "algorithm ippo does not read model.critic_agent_id (read by coma, maa2c, mappo)"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"algo=mappo", "model.hiden=8"}), "(did you mean 'hidden'?)"));
}

// The [model] keys each family reads, with its own defaults.
TEST(RunConfig, EachFamilyResolvesTheModelKeysItReads) {
  const auto mappo = parse_run_config(kMinimal, "c.toml");
  EXPECT_EQ(mappo.model.get_int("hidden"), 64);
  EXPECT_TRUE(mappo.model.get_bool("share_parameters"));  // MAPPO's share_policy
  const auto dial = parse_run_config(kMinimal, "c.toml", {"algo=dial", "model.fc=32"});
  EXPECT_EQ(dial.model.get_int("fc"), 32);
  EXPECT_FALSE(dial.model.get_bool("share_parameters"));  // deeprl_network: a network per agent
  EXPECT_DOUBLE_EQ(dial.algo_params.get_double("reward_divisor"), 5000);
  const std::string resolved = dial.to_toml();
  EXPECT_TRUE(contains(resolved, "[model]\nfc = 32\nhidden = 64\nshare_parameters = false\n")) << resolved;
  EXPECT_FALSE(contains(resolved, "layers")) << resolved;
  // A run directory of this covey reads back with nothing renamed or ignored.
  for (const auto& c : {mappo, dial}) {
    const auto again = parse_run_config(c.to_toml(), "run/config.toml", {}, ConfigOrigin::kRunDirectory);
    EXPECT_TRUE(again.renamed.empty());
    EXPECT_TRUE(again.ignored.empty());
    EXPECT_EQ(again.warning, "");
    EXPECT_EQ(again.to_toml(), c.to_toml());
  }
}

// A run directory written before the renames (tests/data/legacy_runs/dial: update_epochs 2,
// clip_ratio 0.2, reward_norm 900, fc and hidden 8 in [algo_params], and the on-policy family's
// [model], which dial did not read, with hidden 64 and share_parameters true).
TEST(RunConfig, AnEarlierCoveysRunDirectoryKeepsItsValuesUnderTheNewNames) {
  const std::string path = covey::testing::data_path("legacy_runs/dial/config.toml");
  const std::string text = read_file(path);
  std::ostringstream warnings;
  const auto c = load_resolved_config(path, {"train.total_env_steps=60"}, &warnings);
  EXPECT_EQ(c.algo_params.get_int("epochs"), 2);
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("clip"), 0.2);
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("reward_divisor"), 900);
  EXPECT_EQ(c.model.get_int("hidden"), 8);  // [algo_params] hidden, not the unread [model] one
  EXPECT_EQ(c.model.get_int("fc"), 8);
  EXPECT_FALSE(c.model.get_bool("share_parameters"));
  EXPECT_EQ(c.train.get_int("total_env_steps"), 60);
  const std::set<std::string> renamed(c.renamed.begin(), c.renamed.end());
  EXPECT_EQ(renamed, (std::set<std::string>{"algo_params.update_epochs -> algo_params.epochs",
                                            "algo_params.clip_ratio -> algo_params.clip",
                                            "algo_params.reward_norm -> algo_params.reward_divisor",
                                            "algo_params.fc -> model.fc", "algo_params.hidden -> model.hidden",
                                            "algo_params.share_parameters -> model.share_parameters"}));
  const std::set<std::string> ignored(c.ignored.begin(), c.ignored.end());
  for (const char* k : {"model.hidden = 64", "model.share_parameters = true", "model.layers = 2",
                        "model.critic_agent_id = true", "algo_params.lr_decay_steps = 0",
                        "algo_params.entropy_decay_steps = 0", "algo_params.reward_scale = fixed"}) {
    EXPECT_TRUE(ignored.count(k)) << k;
  }
  EXPECT_EQ(ignored.size(), 13u);  // the 10 [model] keys and the 3 removed options
  // One warning line, naming them.
  const std::string w = warnings.str();
  EXPECT_EQ(std::count(w.begin(), w.end(), '\n'), 1) << w;
  EXPECT_TRUE(contains(w, "warning: " + path)) << w;
  EXPECT_TRUE(contains(w, "model.layers = 2")) << w;

  // Written by hand, the same text is refused at its first key that dial does not read.
  EXPECT_TRUE(contains(error_of(text), "algorithm dial does not read algo_params.clip_ratio (renamed")) << error_of(text);
  // A removed option that was on cannot continue as it ran.
  std::string on = text;
  on.replace(on.find("lr_decay_steps = 0"), 18, "lr_decay_steps = 1000");
  EXPECT_TRUE(contains(error_of(on, {}, ConfigOrigin::kRunDirectory),
                       "algo_params.lr_decay_steps = 1000: this covey no longer has that option"))
      << error_of(on, {}, ConfigOrigin::kRunDirectory);
  // Type and range errors stay errors.
  std::string bad = text;
  bad.replace(bad.find("update_epochs = 2"), 17, "update_epochs = 0");
  EXPECT_TRUE(contains(error_of(bad, {}, ConfigOrigin::kRunDirectory), "epochs=0 is out of range"));
}

// A family's scripted policy (covey/envs/mpe/scripted.cpp) is a choice only for its env and group.
TEST(RunConfig, AScriptedPolicyIsAChoiceOnlyForItsEnvAndGroup) {
  const std::string base = "algo = \"ippo\"\n[env]\nname = \"mpe/simple_tag\"\n";
  const auto ok = parse_run_config(base + "[groups.agent]\npolicy = \"scripted:flee\"\n", "ok.toml");
  EXPECT_EQ(ok.group_policy.at("agent"), "scripted:flee");
  try {
    parse_run_config(base + "[groups.adversary]\npolicy = \"scripted:flee\"\n[groups.agent]\npolicy = \"learn\"\n",
                             "bad.toml");
    FAIL() << "scripted:flee accepted for the adversaries";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scripted:flee"), std::string::npos) << what;
    EXPECT_NE(what.find("scripted:chase"), std::string::npos) << what;  // the valid ones are listed
  }
  EXPECT_THROW(parse_run_config("algo = \"ippo\"\n[env]\nname = \"mpe/simple_spread\"\n[groups.agent]\n"
                                        "policy = \"scripted:goal\"\n",
                                        "spread.toml"),
               InputError);
  EXPECT_THROW(make_scripted_policy("scripted:nothing"), InputError);
}

// Mixed teams: a group of the MADDPG family may learn with another of its algorithms
// and hyperparameters of its own, on top of the run's [algo_params] keys its algorithm reads; the
// resolved TOML keeps them. Value-based groups may sit beside them. Other mixes are refused,
// saying why.
TEST(RunConfig, AGroupMayLearnWithAnotherAlgorithmOfTheRunsFamily) {
  const std::string tag = "algo = \"maddpg\"\n[env]\nname = \"mpe/simple_tag\"\n[algo_params]\ncritic_input = "
                          "\"observations\"\nupdates_per_step = 0.5\n";
  const auto c = parse_run_config(tag + "[groups.agent]\nalgo = \"ddpg\"\n[groups.agent.algo_params]\nactor_lr = 0.002\n",
                                  "mixed.toml");
  EXPECT_EQ(c.group_algo.at("agent"), "ddpg");
  EXPECT_FALSE(c.group_algo.count("adversary"));
  const ParamValues& prey = c.group_algo_params.at("agent");
  EXPECT_DOUBLE_EQ(prey.get_double("actor_lr"), 0.002);
  EXPECT_DOUBLE_EQ(prey.get_double("updates_per_step"), 0.5);  // the run's key, which ddpg reads
  EXPECT_DOUBLE_EQ(prey.get_double("critic_lr"), 5e-4);        // ddpg's default
  const auto again = parse_run_config(c.to_toml(), "resolved.toml", {}, ConfigOrigin::kRunDirectory);
  EXPECT_EQ(again.to_toml(), c.to_toml());
  EXPECT_DOUBLE_EQ(again.group_algo_params.at("agent").get_double("actor_lr"), 0.002);

  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.algo=mappo"}),
                       "bad.toml [groups.agent]: algo mappo (on-policy) beside the run's algo maddpg "
                       "(actor-critic on replay): an on-policy learner trains on the rollout just collected"));
  // The value-based family may sit beside the MADDPG family, its groups with one algorithm.
  const auto beside = parse_run_config(tag + "[groups.agent]\nalgo = \"iql\"\n", "beside.toml");
  EXPECT_EQ(beside.group_algo.at("agent"), "iql");
  EXPECT_DOUBLE_EQ(beside.group_algo_params.at("agent").get_double("updates_per_step"), 0.5);
  EXPECT_DOUBLE_EQ(beside.group_algo_params.at("agent").get_double("lr"), 5e-4);  // iql's default
  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.algo=iql", "groups.adversary.algo=vdn"}),
                       "bad.toml [groups.agent]: algo iql and its [algo_params] differ from group adversary's (vdn): "
                       "a run's value-based groups "
                       "learn as one team"));
  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.algo=iql", "groups.adversary.algo=iql",
                                      "groups.adversary.algo_params.lr=0.1"}),
                       "differ from group adversary's (iql)"));
  EXPECT_TRUE(contains(error_of("algo = \"qmix\"\n[env]\nname = \"mpe/simple_tag\"\n", {"groups.agent.algo=iql"}),
                       "the value-based family trains every group with the run's algo and [algo_params]"));
  EXPECT_NO_THROW(parse_run_config("algo = \"qmix\"\n[env]\nname = \"mpe/simple_tag\"\n[groups.agent]\nalgo = \"ddpg\"\n",
                                   "qmix_beside_ddpg.toml"));
  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.algo=ddpg", "groups.agent.algo_params.critic_input=state"}),
                       "bad.toml [groups.agent.algo_params]: algorithm ddpg does not read algo_params.critic_input"));
  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.algo=dddpg"}), "unknown algorithm 'dddpg' (did you mean 'ddpg'?)"));
  EXPECT_TRUE(contains(error_of(tag, {"groups.agent.policy=random", "groups.agent.algo=ddpg"}),
                       "policy = \"random\" does not learn, so it takes no algo or algo_params"));
  EXPECT_TRUE(contains(error_of("algo = \"ippo\"\n[env]\nname = \"mpe/simple_tag\"\n", {"groups.agent.algo_params.lr=0.1"}),
                       "the on-policy family trains every group with the run's algo and [algo_params]"));
}

}  // namespace
}  // namespace covey::config
