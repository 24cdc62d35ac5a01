// Checkpoints: a resumed run continues exactly as an uninterrupted one; a loaded Policy acts as
// the trainer's models did; damaged checkpoints are clear errors.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/eval/evaluate.h"
#include "covey/train/checkpoint.h"
#include "covey/policy/policy.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

const char* kSpread = R"(
name = "resume"
seed = 11
algo = "mappo"
[env]
name = "mpe/simple_spread"
num_envs = 8
[algo_params]
rollout_steps = 25
epochs = 2
minibatches = 2
[model]
hidden = 16
[train]
total_env_steps = 2000
log_every = 200
eval_every = 1000
eval_episodes = 10
eval_num_envs = 4
checkpoint_every = 1000
final_eval_episodes = 20
torch_threads = 1
)";

std::vector<std::vector<std::string>> rows(const std::string& csv) {
  std::vector<std::vector<std::string>> out;
  std::stringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    out.push_back(cells);
  }
  return out;
}

// Every column but the timing ones.
std::vector<std::vector<std::string>> without_timing(std::vector<std::vector<std::string>> table) {
  const auto header = table[0];
  for (auto& row : table) {
    std::vector<std::string> kept;
    for (size_t i = 0; i < row.size(); ++i) {
      if (header[i] == "wall_s" || header[i] == "eval_wall_s" || header[i] == "steps_per_s") continue;
      kept.push_back(row[i]);
    }
    row = kept;
  }
  return table;
}

struct ResumeCase {
  std::string algo;
  std::string algo_params;  // replaces kSpread's [algo_params] section
  std::vector<std::string> overrides;
};

std::string with_algo(const ResumeCase& c) {
  const std::string toml = kSpread;
  const auto algo = toml.find("algo = ");
  const auto env = toml.find("[env]");
  const auto params = toml.find("[algo_params]");
  const auto model = toml.find("[model]");
  return toml.substr(0, algo) + "algo = \"" + c.algo + "\"\n" + toml.substr(env, params - env) + "[algo_params]\n" +
         c.algo_params + toml.substr(model);
}

class Resume : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(Resume, ResumedRunWritesTheSameRowsAsAnUninterruptedOne) {
  const std::string whole = temp_dir("whole"), parts = temp_dir("parts");
  const std::string toml = with_algo(GetParam());
  auto first_half = GetParam().overrides;
  first_half.push_back("train.total_env_steps=1000");
  train_toml(toml, GetParam().overrides, whole);
  train_toml(toml, first_half, parts);
  // Rows past the checkpoint that a crashed run had written are dropped and rewritten.
  { std::ofstream(parts + "/metrics.csv", std::ios::app) << "1200,junk\n1400,half a li"; }
  train::TrainOptions options;
  options.run_dir = parts;
  options.resume = true;
  train::train(train::load_resume_config(parts, {"train.total_env_steps=2000"}), options);
  const auto a = without_timing(rows(read_text(whole + "/metrics.csv")));
  const auto b = without_timing(rows(read_text(parts + "/metrics.csv")));
  ASSERT_EQ(a.size(), 11u);  // header + rows at 200, 400, ..., 2000
  EXPECT_EQ(a, b);
  // Its checkpoints are where the uninterrupted run's are.
  const auto names = [](const std::string& run) {
    std::vector<std::string> out;
    for (const auto& c : train::list_checkpoints(run)) out.push_back(fs::path(c).filename().string());
    return out;
  };
  EXPECT_EQ(names(whole), names(parts));
  // The final evaluations agree too (their checkpoint paths name the two run directories).
  auto eval_whole = nlohmann::json::parse(read_text(whole + "/eval.json"));
  auto eval_parts = nlohmann::json::parse(read_text(parts + "/eval.json"));
  EXPECT_EQ(eval_whole["checkpoint"], whole + "/checkpoints/" + train::checkpoint_name(2000));
  EXPECT_EQ(eval_parts["checkpoint"], parts + "/checkpoints/" + train::checkpoint_name(2000));
  eval_whole.erase("checkpoint");
  eval_parts.erase("checkpoint");
  EXPECT_EQ(eval_whole, eval_parts);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

// MLP and recurrent models (whose hidden states the checkpoint carries), and an A2C learner
// (whose target critic it carries).
const char* kPpoParams = "rollout_steps = 25\nepochs = 2\nminibatches = 2\n";
const char* kReplayParams =
    "buffer_size = 800\nbatch_size = 32\nlearning_starts = 100\nupdates_per_step = 0.5\ntarget_update = 10\n";
INSTANTIATE_TEST_SUITE_P(
    Models, Resume,
    ::testing::Values(ResumeCase{"mappo", kPpoParams, {}},
                      // An ARE set encoder before the actor and the local critic.
                      ResumeCase{"ippo", kPpoParams, {"env.params.observation=entities", "model.encoder=are"}},
                      ResumeCase{"mappo", kPpoParams, {"model.recurrent=true", "algo_params.chunk_length=5"}},
                      ResumeCase{"maa2c", "rollout_steps = 25\n", {"model.recurrent=true"}},
                      // PPO's adaptive KL penalty: its weight is learner state.
                      ResumeCase{"ippo", kPpoParams, {"algo_params.kl_coef=0.2", "env.params.continuous_actions=true"}},
                      // COMA's own critic, its target and the return statistics.
                      ResumeCase{"coma", "rollout_steps = 25\n", {}},
                      // Off-policy: the replay buffer, the target networks and the update debt.
                      ResumeCase{"qmix", kReplayParams, {}},
                      ResumeCase{"iql", kReplayParams, {"algo_params.n_step=3"}},
                      // A recurrent agent: whole episodes, and its hidden state while exploring.
                      ResumeCase{"vdn", kReplayParams, {"model.recurrent=true"}},
                      // Deterministic policies: Box actions; Discrete ones with a delayed actor.
                      ResumeCase{"maddpg", kReplayParams, {"env.params.continuous_actions=true"}},
                      ResumeCase{"matd3", kReplayParams, {}},
                      ResumeCase{"masac", kReplayParams, {"env.params.continuous_actions=true"}},
                      // Set encoders before a QMIX agent network and a soft actor.
                      ResumeCase{"qmix", kReplayParams,
                                 {"env.params.observation=entities", "model.encoder=mean", "model.agent_id=false"}},
                      ResumeCase{"masac", kReplayParams,
                                 {"env.params.continuous_actions=true", "env.params.observation=entities",
                                  "model.encoder=gat", "model.encoder_heads=2", "model.agent_id=false"}},
                      ResumeCase{"mad4pg", kReplayParams, {"env.params.continuous_actions=true", "algo_params.v_min=-30"}},
                      // A mixed team: MADDPG pursuers beside a DDPG prey with its own learning rate.
                      ResumeCase{"maddpg", kReplayParams,
                                 {"env.name=mpe/simple_tag", "env.params.continuous_actions=true",
                                  "groups.agent.algo=ddpg", "groups.agent.algo_params.actor_lr=0.001"}},
                      // Two learners, two replays: MADDPG critics that read an IQL prey's actions,
                      // and a QMIX team beside a MATD3 prey.
                      ResumeCase{"maddpg", kReplayParams, {"env.name=mpe/simple_tag", "groups.agent.algo=iql"}},
                      ResumeCase{"qmix", kReplayParams,
                                 {"env.name=mpe/simple_tag", "groups.agent.algo=matd3"}}));

// episodes.csv: one row per training episode, consistent with metrics.csv, stopped by an episode
// budget, and written again exactly by a resumed run (here one resumed from an episode budget's
// stop, between boundaries).
const char* kRescue = R"(
name = "episodes"
seed = 5
algo = "iql"
[env]
name = "rescue/grid"
num_envs = 3
[env.params]
width = 5
height = 5
[algo_params]
buffer_size = 2000
batch_size = 16
learning_starts = 32
target_update = 5
epsilon_unit = "episodes"
epsilon_anneal_steps = 50
[model]
hidden = 16
[train]
total_env_steps = 1000000
total_episodes = 90
episode_log = true
log_every = 60
eval_every = 0
checkpoint_every = 100
final_eval_episodes = 0
torch_threads = 1
)";

TEST(EpisodeLog, OneRowPerEpisodeAnEpisodeBudgetAndAnExactResume) {
  const std::string whole = temp_dir("episodes_whole"), parts = temp_dir("episodes_parts");
  train_toml(kRescue, {}, whole);
  const auto episodes = rows(read_text(whole + "/episodes.csv"));
  const auto metrics = rows(read_text(whole + "/metrics.csv"));
  ASSERT_EQ(episodes[0], (std::vector<std::string>{"episode", "env_steps", "return/uav", "team_return_sum",
                                                   "cells_explored", "steps", "humans_found", "humans_delivered",
                                                   "converged", "exploration_rate", "battery_left"}));
  // The budget: the iteration that finished the 90th episode was the last (3 envs: up to 2 more).
  const int64_t n = static_cast<int64_t>(episodes.size()) - 1;
  EXPECT_GE(n, 90);
  EXPECT_LE(n, 92);
  EXPECT_EQ(std::stoll(metrics.back()[2]), n);  // metrics.csv's episodes column counts the same
  for (int64_t e = 1; e <= n; ++e) {
    EXPECT_EQ(std::stoll(episodes[e][0]), e - 1);
    if (e > 1) {
      EXPECT_GE(std::stoll(episodes[e][1]), std::stoll(episodes[e - 1][1]));
    }
    // Three drones: the team's sum is three times the group's per-drone return.
    EXPECT_NEAR(std::stod(episodes[e][3]), 3 * std::stod(episodes[e][2]), 1e-6);  // 10 digits each
  }
  // metrics.csv's first row averages the episodes that ended by then.
  const int64_t first = std::stoll(metrics[1][2]);
  ASSERT_GT(first, 0);
  double sum = 0;
  for (int64_t e = 1; e <= first; ++e) sum += std::stod(episodes[e][2]);
  EXPECT_NEAR(std::stod(metrics[1][6]), sum / static_cast<double>(first), 1e-6);
  EXPECT_LE(std::stoll(episodes[first][1]), std::stoll(metrics[1][0]));

  train_toml(kRescue, {"train.total_episodes=40"}, parts);
  { std::ofstream(parts + "/episodes.csv", std::ios::app) << "41,99999,junk\n42,1"; }  // a crash's leftovers
  train::TrainOptions options;
  options.run_dir = parts;
  options.resume = true;
  train::train(train::load_resume_config(parts, {"train.total_episodes=90"}), options);
  EXPECT_EQ(read_text(parts + "/episodes.csv"), read_text(whole + "/episodes.csv"));
  fs::remove_all(whole);
  fs::remove_all(parts);
}

// A run that goes non-finite later keeps the checkpoints it wrote while it was sound and names the
// newest. To get there, a sound run's config is edited before resuming it, so that from the
// checkpoint on its rewards overflow float32.
TEST(Checkpoint, ADivergedRunNamesTheLastGoodCheckpointAndWritesNoOther) {
  const std::string dir = temp_dir("diverge");
  train_toml(R"(
name = "diverge"
seed = 5
algo = "ippo"
[env]
name = "toy/bandit"
num_envs = 4
[env.params]
reward_scale = 2.0
[algo_params]
rollout_steps = 4
[train]
total_env_steps = 32
eval_every = 0
checkpoint_every = 16
final_eval_episodes = 0
torch_threads = 1
)", {}, dir);
  std::string config = read_text(dir + "/config.toml");
  const auto at = config.find("reward_scale = 2");
  ASSERT_NE(at, std::string::npos) << config;
  config.replace(at, config.find('\n', at) - at, "reward_scale = 1e300");
  { std::ofstream(dir + "/config.toml") << config; }
  const auto before = train::list_checkpoints(dir);
  ASSERT_EQ(before.size(), 2u);
  train::TrainOptions options;
  options.run_dir = dir;
  options.resume = true;
  try {
    train::train(train::load_resume_config(dir, {"train.total_env_steps=64"}), options);
    ADD_FAILURE() << "the resumed run did not diverge";
  } catch (const train::TrainingDiverged& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("training diverged at env step 48: "), std::string::npos) << message;
    EXPECT_NE(message.find("last good checkpoint: " + before.back()), std::string::npos) << message;
  }
  EXPECT_EQ(train::list_checkpoints(dir), before);
  fs::remove_all(dir);
}

TEST(Checkpoint, KeepsTheNewestCheckpointsOnly) {
  const std::string dir = temp_dir("keep");
  train_toml(kSpread, {"train.checkpoint_every=400", "train.keep_checkpoints=2"}, dir);
  const auto all = train::list_checkpoints(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(fs::path(all[0]).filename(), train::checkpoint_name(1600));
  EXPECT_EQ(fs::path(all[1]).filename(), train::checkpoint_name(2000));
  fs::remove_all(dir);
}

// checkpoint_replay = false: checkpoints without the replay buffer, far smaller; a resumed run
// refills its buffer and goes on (not the same rows: the resume is inexact by design).
TEST(Checkpoint, WithoutTheReplayACheckpointIsSmallAndARunStillResumes) {
  const ResumeCase c{"qmix", kReplayParams, {}};
  const std::string with = temp_dir("with_replay"), without = temp_dir("without_replay");
  train_toml(with_algo(c), {"train.total_env_steps=1000"}, with);
  train_toml(with_algo(c), {"train.total_env_steps=1000", "algo_params.checkpoint_replay=false"}, without);
  const auto size = [](const std::string& run) {
    return fs::file_size(fs::path(train::list_checkpoints(run).back()) / "learner.pt");
  };
  EXPECT_LT(2 * size(without), size(with)) << size(without) << " vs " << size(with);
  train::TrainOptions options;
  options.run_dir = without;
  options.resume = true;
  const auto summary = train::train(train::load_resume_config(without, {"train.total_env_steps=2000"}), options);
  EXPECT_EQ(summary.env_steps, 2000);
  EXPECT_GT(summary.gradient_updates, 0);
  fs::remove_all(with);
  fs::remove_all(without);
}

TEST(Policy, LoadedPolicyReproducesTheTrainersGreedyEvaluation) {
  const std::string dir = temp_dir("policy");
  const auto summary = train_toml(kSpread, {}, dir);
  const auto policy = policy::Policy::load(dir);
  EXPECT_EQ(policy.env_name(), "mpe/simple_spread");
  EXPECT_EQ(policy.env_steps(), 2000);
  eval::EvalOptions o;
  o.episodes = 20;
  o.num_envs = 3;  // another batch size than the trainer's evaluation used
  const EnvFactory factory(policy.env_name(), policy.env_params());
  const auto report = eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), o), o);
  EXPECT_EQ(report["groups"].dump(), summary.final_eval["groups"].dump());
  EXPECT_EQ(report["metrics"].dump(), summary.final_eval["metrics"].dump());

  // Single-env acting matches the batched form row by row.
  auto obs = torch::randn({5, 3, 18});
  auto batched = policy.act(0, obs);
  for (int64_t m = 0; m < 5; ++m) {
    auto row = obs[m].contiguous();
    const auto one = policy.act_discrete(0, std::span<const float>(row.data_ptr<float>(), 54));
    for (int64_t i = 0; i < 3; ++i) EXPECT_EQ(one[i], batched[m][i].item<int64_t>());
  }
  EXPECT_THROW(policy.act_discrete(0, std::vector<float>(10, 0.0f)), InputError);
  fs::remove_all(dir);
}

TEST(Checkpoint, DamagedFilesAreInputErrorsNamingTheFile) {
  const std::string dir = temp_dir("damaged");
  train_toml(kSpread, {"train.total_env_steps=400", "train.final_eval_episodes=0"}, dir);
  const std::string ckpt = train::list_checkpoints(dir).back();
  const std::string learner = ckpt + "/learner.pt";
  const std::string intact = read_text(learner);
  fs::resize_file(learner, intact.size() / 2);
  try {
    policy::Policy::load(dir);
    FAIL() << "a truncated learner.pt loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("learner.pt"), std::string::npos) << e.what();
  }
  train::TrainOptions options;
  options.run_dir = dir;
  options.resume = true;
  EXPECT_THROW(train::train(train::load_resume_config(dir, {}), options), InputError);
  { std::ofstream(learner, std::ios::binary | std::ios::trunc) << intact; }
  { std::ofstream(ckpt + "/policy.json") << "{\"env\": "; }
  try {
    policy::Policy::load(ckpt);
    FAIL() << "a truncated policy.json loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("policy.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(policy::Policy::load(dir + "/nowhere"), InputError);
  fs::remove_all(dir);
}

TEST(Checkpoint, ResumeRefusesOtherThanTrainOverridesAndNonRuns) {
  const std::string dir = temp_dir("refuse");
  EXPECT_THROW(train::load_resume_config(dir, {}), InputError);  // no config.toml
  train_toml(kSpread, {"train.total_env_steps=200", "train.final_eval_episodes=0"}, dir);
  EXPECT_THROW(train::load_resume_config(dir, {"algo_params.lr=0.1"}), InputError);
  EXPECT_NO_THROW(train::load_resume_config(dir, {"train.total_env_steps=400"}));
  // A new run refuses a directory that already holds one.
  EXPECT_THROW(train_toml(kSpread, {}, dir), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace covey::testing

namespace covey::testing {
namespace {

TEST(Policy, RecurrentPolicyNeedsAndAdvancesItsHiddenState) {
  const std::string dir = temp_dir("gru-policy");
  train_toml(kSpread, {"model.recurrent=true", "algo_params.chunk_length=5", "train.total_env_steps=200",
                       "train.final_eval_episodes=0"},
             dir);
  const auto policy = policy::Policy::load(dir);
  ASSERT_TRUE(policy.recurrent(0));
  auto obs = torch::randn({2, 3, 18});
  EXPECT_THROW(policy.act(0, obs), InputError);
  EXPECT_THROW(policy.act_discrete(0, std::vector<float>(54, 0.0f)), InputError);
  auto h = policy.initial_hidden(0, 2);
  policy.act(0, obs, {}, &h);
  EXPECT_GT(h.abs().sum().item<float>(), 0.0f);  // the state moved
  fs::remove_all(dir);
}

}  // namespace
}  // namespace covey::testing
