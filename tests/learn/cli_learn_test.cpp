// The learning commands end to end: covey train, eval, algos and bench train, their files and
// their exit codes.
#include <gtest/gtest.h>

#include "covey/core/files.h"
#include "tests/cli_support.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

const char* kConfig = R"(
name = "cli"
algo = "mappo"
[env]
name = "mpe/simple_spread"
num_envs = 8
[algo_params]
epochs = 1
[model]
hidden = 16
[train]
total_env_steps = 400
log_every = 200
eval_every = 200
eval_episodes = 5
final_eval_episodes = 10
torch_threads = 1
)";

using LearnCli = CliTest;

TEST_F(LearnCli, TrainWritesARunAndEvalReadsIt) {
  const std::string config = write("c.toml", std::string(kConfig));
  const std::string run = (dir_ / "run").string();
  auto r = covey("train " + config + " --run-dir " + run + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("run: " + run), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("agent"), std::string::npos);
  for (const char* f : {"config.toml", "metrics.csv", "eval.json"}) EXPECT_TRUE(fs::exists(fs::path(run) / f)) << f;
  EXPECT_FALSE(fs::is_empty(fs::path(run) / "checkpoints"));

  r = covey("eval " + run + " --episodes 7 --out " + (dir_ / "e.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir_ / "e.json"));
  EXPECT_EQ(report["episodes"], 7);
  EXPECT_EQ(report["env"], "mpe/simple_spread");
  EXPECT_TRUE(report["groups"]["agent"].contains("return_ci95"));

  r = covey("eval " + run + " " + run + " --episodes 3 --stochastic --out " + (dir_ / "seeds.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto seeds = nlohmann::json::parse(slurp(dir_ / "seeds.json"));
  EXPECT_EQ(seeds["across_seeds"]["runs"], 2);
  EXPECT_EQ(seeds["runs"].size(), 2u);
  EXPECT_EQ(seeds["stochastic"], true);

  r = covey("train --resume " + run + " --set algo_params.lr=0.1 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("[train] keys only"), std::string::npos) << r.err;
  r = covey("train --resume " + run + " --set train.total_env_steps=600 --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("env steps: 600"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << "a run of this covey resumed with a warning: " << r.err;

  // The resumed run's checkpoint lists every env parameter, a fresh run's only those its config
  // gave: seeds of one config still evaluate together, a different N does not.
  const std::string seed1 = (dir_ / "seed1").string();
  ASSERT_EQ(covey("train " + config + " --set seed=1 --run-dir " + seed1 + " --quiet").code, 0);
  r = covey("eval " + run + " " + seed1 + " --episodes 3 --out " + (dir_ / "two.json").string());
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string n2 = (dir_ / "n2").string();
  ASSERT_EQ(covey("train " + config + " --set env.params.N=2 --run-dir " + n2 + " --quiet").code, 0);
  r = covey("eval " + run + " " + n2 + " --episodes 3 --out " + (dir_ / "mixed.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("targets must share one configuration"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "mixed.json"));
}

// train.blas_kernels = "avx512": the run says which kernels ran, its policy records the setting,
// and covey eval selects it again, so that it gives the run's own final evaluation back.
TEST_F(LearnCli, AnAvx512RunRecordsItsKernelsAndEvalUsesThemAgain) {
  const std::string config = write("c.toml", std::string(kConfig));
  const std::string run = (dir_ / "run").string();
  auto r = covey("train " + config + " --set train.blas_kernels=avx512 --run-dir " + run + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("blas_kernels = avx512: "), std::string::npos) << r.out;
  const auto policy = nlohmann::json::parse(slurp(fs::path(run) / "checkpoints" / "000000000400" / "policy.json"));
  EXPECT_EQ(policy["blas_kernels"], "avx512");
  r = covey("eval " + run + " --episodes 10 --out " + (dir_ / "e.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("blas_kernels = avx512: "), std::string::npos) << r.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "e.json"))["groups"],
            nlohmann::json::parse(slurp(fs::path(run) / "eval.json"))["groups"]);

  const std::string plain = (dir_ / "plain").string();
  r = covey("train " + config + " --run-dir " + plain + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("blas_kernels"), std::string::npos) << "the default says nothing: " << r.out;
  EXPECT_FALSE(nlohmann::json::parse(slurp(fs::path(plain) / "checkpoints" / "000000000400" / "policy.json"))
                   .contains("blas_kernels"));
  EXPECT_EQ(covey("train " + config + " --set train.blas_kernels=sse2 --run-dir " + (dir_ / "bad").string()).code, 2);
}

// Fixed policies without a trained run: the baseline a learned team is compared with. Scripted
// pursuers tag a scripted prey more than random ones do; unnamed groups act at random; a policy
// that is not the group's, or a group the env lacks, is refused before anything is written.
TEST_F(LearnCli, ExportWritesOnePolicyFileThatEvalReads) {
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(covey("train " + write("c.toml", std::string(kConfig)) + " --run-dir " + run + " --quiet").code, 0);
  const std::string file = (dir_ / "team.covey").string();
  auto r = covey("export " + run + " --out " + file);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("to " + file), std::string::npos) << r.out;
  // Its evaluation is the run's, and lands beside the file.
  ASSERT_EQ(covey("eval " + file + " --episodes 5").code, 0);
  ASSERT_EQ(covey("eval " + run + " --episodes 5 --out " + (dir_ / "run.json").string()).code, 0);
  auto report = nlohmann::json::parse(slurp(file + ".eval.json"));
  EXPECT_EQ(report["groups"], nlohmann::json::parse(slurp(dir_ / "run.json"))["groups"]);

  r = covey("export " + (dir_ / "missing").string() + " --out " + (dir_ / "x.covey").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  r = covey("export " + run + " --out " + dir_.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  r = covey("export " + run);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x.covey"));
}

TEST_F(LearnCli, EvalOfFixedPoliciesGivesTheScriptedBaseline) {
  const std::string scripted = (dir_ / "scripted.json").string(), random = (dir_ / "random.json").string();
  auto r = covey("eval --env mpe/simple_tag --policy adversary=scripted:chase --policy agent=scripted:flee --episodes 200 "
                 "--out " + scripted);
  ASSERT_EQ(r.code, 0) << r.err;
  r = covey("eval --env mpe/simple_tag --policy agent=scripted:flee --episodes 200 --out " + random);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto chase = nlohmann::json::parse(read_file(scripted));
  const auto anyhow = nlohmann::json::parse(read_file(random));
  EXPECT_GT(chase["metrics"]["tags"]["mean"].get<double>(), 2 * anyhow["metrics"]["tags"]["mean"].get<double>())
      << chase["metrics"].dump() << " vs " << anyhow["metrics"].dump();
  EXPECT_EQ(chase["policies"], nlohmann::json::array({"adversary=scripted:chase", "agent=scripted:flee"}));
  const std::string bad = (dir_ / "bad.json").string();
  r = covey("eval --env mpe/simple_tag --policy agent=scripted:chase --out " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--policy agent=scripted:chase: not a policy of group agent"), std::string::npos) << r.err;
  r = covey("eval --env mpe/simple_tag --policy prey=noop --out " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not have (its groups: adversary, agent)"), std::string::npos) << r.err;
  r = covey("eval --policy agent=noop --out " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(LearnCli, BadInputExitsWithTwoAndNamesIt) {
  auto r = covey("train");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("CONFIG"), std::string::npos) << r.err;
  r = covey("train " + (dir_ / "missing.toml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot read config file"), std::string::npos) << r.err;
  const std::string bad = write("bad.toml", std::string(kConfig) + "bogus_key = 1\n");
  r = covey("train " + bad + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bogus_key"), std::string::npos) << r.err;
  r = covey("train " + write("c.toml", std::string(kConfig)) + " --set algo_params.clip=5e6 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("clip=5e+06 is out of range [0, 10]"), std::string::npos) << r.err;
  r = covey("eval " + (dir_ / "nowhere").string());
  EXPECT_EQ(r.code, 2);
  r = covey("eval " + dir_.string() + " --episodes 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--episodes"), std::string::npos) << r.err;
  r = covey("algos --algo mapo");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'mappo'"), std::string::npos) << r.err;
}

// Rewards past float32's range make the losses infinite at the first update: the run stops with
// exit code 1, names what went non-finite, and writes no checkpoint from the diverged state.
TEST_F(LearnCli, ADivergingRunStopsWithExitCodeOne) {
  const std::string config = write("bandit.toml", std::string(R"(
name = "diverge"
algo = "ippo"
[env]
name = "toy/bandit"
num_envs = 4
[env.params]
reward_scale = 1e300
[algo_params]
rollout_steps = 4
[train]
total_env_steps = 64
eval_every = 0
checkpoint_every = 16
torch_threads = 1
)"));
  const std::string run = (dir_ / "run").string();
  const auto r = covey("train " + config + " --run-dir " + run + " --quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("training diverged at env step 16: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not finite; last good checkpoint: none"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(fs::path(run) / "checkpoints") || fs::is_empty(fs::path(run) / "checkpoints"));
}

// Evaluation on a reference's own seeds, with evaluation-only env parameters: the listed seeds are
// the episodes' reset seeds, whatever their order; parameters that would change what the policy
// sees are refused.
TEST_F(LearnCli, EvalRunsTheListedEpisodeSeedsWithEvaluationOnlyParameters) {
  const std::string config = write("cacc.toml", std::string(R"(
name = "cacc"
algo = "ia2c"
[env]
name = "cacc/catchup"
num_envs = 2
[env.params]
n_vehicle = 3
train_reward = true
[train]
total_env_steps = 1200
eval_every = 0
final_eval_episodes = 2
torch_threads = 1
)"));
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(covey("train " + config + " --run-dir " + run + " --quiet").code, 0);
  const std::string common = "eval " + run + " --param train_reward=false --param reference_seeding=true";
  auto r = covey(common + " --episode-seeds 2000:2500:10 --out " + (dir_ / "fifty.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fifty = nlohmann::json::parse(slurp(dir_ / "fifty.json"));
  EXPECT_EQ(fifty["episodes"], 50);
  ASSERT_EQ(fifty["episode_seeds"].size(), 50u);
  EXPECT_EQ(fifty["episode_seeds"][49], 2490);
  r = covey(common + " --episode-seeds 2000:2020:10 --out " + (dir_ / "a.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = covey(common + " --episode-seeds 2010,2000 --out " + (dir_ / "b.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(dir_ / "a.json")), b = nlohmann::json::parse(slurp(dir_ / "b.json"));
  EXPECT_EQ(a["metrics"]["r_bar"]["mean"], b["metrics"]["r_bar"]["mean"]);
  r = covey(common + " --episode-seeds 2000,2000 --out " + (dir_ / "same.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "same.json"))["metrics"]["r_bar"]["std"], 0.0);

  r = covey("eval " + run + " --param comm_topology=chain --episodes 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("differ from those"), std::string::npos) << r.err;
  r = covey("eval " + run + " --episode-seeds 3,x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'x' is not a seed"), std::string::npos) << r.err;
  r = covey("eval " + run + " --episodes 4 --episode-seeds 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("disagrees"), std::string::npos) << r.err;
}

// A key the algorithm does not read is refused before any work, naming the key and the algorithm.
TEST_F(LearnCli, TrainRefusesAKeyTheAlgorithmDoesNotRead) {
  const std::string config = write("c.toml", std::string(kConfig));
  auto r = covey("train " + config + " --set algo=dial --set model.layers=3 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("algorithm dial does not read model.layers (read by coma, ddpg, ia2c, ippo, iql, maa2c, mad4pg, "
                       "maddpg, mappo, masac, matd3, qmix, vdn)"),
            std::string::npos)
      << r.err;
  r = covey("train " + config + " --set algo_params.update_epochs=2 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("algorithm mappo does not read algo_params.update_epochs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

// Run directories written before [model] held every family's networks and before the networked
// family's keys took the on-policy names (covey at commit 9e6747b, tests/data/legacy_runs: dial
// with update_epochs 2, clip_ratio 0.2 and reward_norm 900; ippo, whose config.toml lists
// model.critic_agent_id, which only a centralised critic reads). Each resumes with two warnings
// (its keys, and its checkpoint without files.json, read unverified) and evaluates; its policy acts
// as when it was trained.
TEST_F(LearnCli, RunsWrittenBeforeTheRenamesResumeWithTheirWarningsAndEvaluate) {
  struct Legacy {
    const char* name;
    int64_t steps, more;
    const char* warned;
  };
  for (const Legacy& l : {Legacy{"dial", 40, 60, "algo_params.update_epochs -> algo_params.epochs"},
                          Legacy{"ippo", 52, 78, "model.critic_agent_id = true"}}) {
    const fs::path run = dir_ / l.name;
    fs::copy(data_path(std::string("legacy_runs/") + l.name), run, fs::copy_options::recursive);
    const auto trained = nlohmann::json::parse(slurp(run / "eval.json"));

    auto r = covey("eval " + run.string() + " --episodes 2 --num-envs 2 --out " + (dir_ / "e.json").string());
    ASSERT_EQ(r.code, 0) << l.name << ": " << r.err;
    const auto evaluated = nlohmann::json::parse(slurp(dir_ / "e.json"));
    EXPECT_EQ(evaluated["env_steps"], l.steps) << l.name;
    EXPECT_EQ(evaluated["groups"], trained["groups"]) << l.name << ": the loaded policy acts otherwise";

    r = covey("train --resume " + run.string() + " --set train.total_env_steps=" + std::to_string(l.more) + " --quiet");
    ASSERT_EQ(r.code, 0) << l.name << ": " << r.err;
    EXPECT_NE(r.out.find("env steps: " + std::to_string(l.more)), std::string::npos) << r.out;
    size_t warnings = 0;
    for (size_t at = r.err.find("warning:"); at != std::string::npos; at = r.err.find("warning:", at + 1)) ++warnings;
    EXPECT_EQ(warnings, 2u) << r.err;
    EXPECT_NE(r.err.find(l.warned), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("has no files.json (an earlier covey wrote it): its files are not verified"), std::string::npos)
        << r.err;
  }
}

TEST_F(LearnCli, AlgosListsEveryHyperparameterWithItsSource) {
  const auto r = covey("algos");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"ippo:", "mappo:", "ia2c:", "maa2c:", "dial:", "gae_lambda", "n_steps", "config.py",
                           "EPyMARL", "[model] hidden", "num_lstm", "reward_divisor"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST_F(LearnCli, BenchTrainReportsSpeedAndTargets) {
  const std::string config = write("c.toml", std::string(kConfig));
  const auto r = covey("bench train --config " + config + " --targets -1000,0 --set train.total_env_steps=400 --set train.eval_every=200");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("env-steps/s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("target -1000.00: reached"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("target 0.00: not reached"), std::string::npos) << r.out;
  // Two iterations of 25 steps on 8 envs, one epoch of one minibatch each.
  EXPECT_NE(r.out.find("gradient updates: 2 ="), std::string::npos) << r.out;
}

TEST_F(LearnCli, BenchTrainCountsTheUpdatesAnOffPolicyLearnerOwes) {
  const std::string config = write("v.toml", std::string("name = \"v\"\nalgo = \"vdn\"\n[env]\nname = \"mpe/simple_spread\"\nnum_envs = 8\n"
                                             "[algo_params]\nlearning_starts = 80\nbatch_size = 16\nupdates_per_step = 0.5\n"
                                             "[train]\ntorch_threads = 1\n"));
  const auto r = covey("bench train --config " + config + " --targets 0 --set train.total_env_steps=400");
  ASSERT_EQ(r.code, 0) << r.err;
  // 50 vector steps; from the 10th (80 transitions stored) on, half an update each: 41 / 2 -> 20.
  EXPECT_NE(r.out.find("gradient updates: 20 ="), std::string::npos) << r.out;
}

}  // namespace
}  // namespace covey::testing
