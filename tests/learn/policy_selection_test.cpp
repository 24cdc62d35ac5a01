// train.select_policy = "best_validation": the evaluations during training run on held-out seeds,
// the best of them is kept as checkpoints/best/, eval.json scores it and eval_last.json the last
// policy; a loaded run acts with the best; resuming keeps the choice; bad settings are errors.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/eval/evaluate.h"
#include "covey/train/checkpoint.h"
#include "covey/config/run_config.h"
#include "covey/policy/policy.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

const char* kSelecting = R"(
name = "select"
seed = 3
algo = "mappo"
[env]
name = "mpe/simple_spread"
num_envs = 8
[algo_params]
rollout_steps = 25
epochs = 2
minibatches = 2
lr = 1e-2
[model]
hidden = 16
[train]
total_env_steps = 4000
log_every = 200
eval_every = 600
eval_episodes = 6
eval_num_envs = 3
validation_seeds_from = 500
validation_seeds_step = 7
eval_seeds_from = 0
select_policy = "best_validation"
checkpoint_every = 1000
final_eval_episodes = 10
torch_threads = 1
)";

// (env_steps, the column's value) of every metrics.csv row with an evaluation.
std::vector<std::pair<int64_t, double>> evaluations(const std::string& run,
                                                    const std::string& name = "eval_return/agent") {
  std::stringstream in(read_text(run + "/metrics.csv"));
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
  const auto column = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::pair<int64_t, double>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
    if (static_cast<size_t>(column) < cells.size() && !cells[column].empty()) {
      out.emplace_back(std::stoll(cells[0]), std::stod(cells[column]));
    }
  }
  return out;
}

TEST(PolicySelection, KeepsTheBestValidationEvaluationAndScoresItOnTheFinalSeeds) {
  const std::string run = temp_dir("select");
  const auto summary = train_toml(kSelecting, {}, run);
  const auto evals = evaluations(run);
  // At 600, 1200, ..., 3600, and once more after the last update.
  ASSERT_EQ(evals.size(), 7u);
  EXPECT_EQ(evals.back().first, 4000);
  auto best = evals.front();
  for (const auto& e : evals) {
    if (e.second > best.second) best = e;
  }
  // With this seed the best is neither the first evaluation nor the last policy.
  EXPECT_NE(best.first, evals.front().first);
  EXPECT_NE(best.first, evals.back().first);

  const auto& report = summary.final_eval;
  ASSERT_TRUE(report.contains("selected_by")) << report.dump(2);
  EXPECT_EQ(report["env_steps"], best.first);
  EXPECT_EQ(report["selected_by"]["select_metric"], "return");
  EXPECT_NEAR(report["selected_by"]["validation_score"].get<double>(), best.second, 1e-8);  // csv: 10 digits
  EXPECT_EQ(report["checkpoint"], run + "/checkpoints/best");
  EXPECT_EQ(read_text(run + "/eval.json"), report.dump(2) + "\n");
  // The final evaluation is on eval_seeds_from's seeds, not the validation seeds.
  EXPECT_EQ(report["episode_seeds"][1], 1);
  const auto last = nlohmann::json::parse(read_text(run + "/eval_last.json"));
  EXPECT_EQ(last["env_steps"], 4000);
  EXPECT_EQ(last["checkpoint"], train::list_checkpoints(run).back());

  // A loaded run acts with the chosen policy: it reproduces eval.json, and the newest checkpoint
  // reproduces eval_last.json.
  const auto score = [](const policy::Policy& policy) {
    eval::EvalOptions o;
    o.episodes = 10;
    o.num_envs = 3;
    for (uint64_t j = 0; j < 10; ++j) o.episode_seeds.push_back(j);
    const EnvFactory factory(policy.env_name(), policy.env_params());
    return nlohmann::json(eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), o), o)["groups"]);
  };
  const auto chosen = policy::Policy::load(run);
  EXPECT_EQ(chosen.env_steps(), best.first);
  EXPECT_EQ(score(chosen), nlohmann::json(report["groups"]));
  EXPECT_EQ(score(policy::Policy::load(train::list_checkpoints(run).back())), last["groups"]);
  fs::remove_all(run);
}

TEST(PolicySelection, ComparesAnEnvMetricWhenAsked) {
  const std::string run = temp_dir("select_metric");
  const auto summary =
      train_toml(kSelecting, {"train.select_metric=collisions", "train.select_goal=min", "algo_params.lr=3e-2"}, run);
  const auto evals = evaluations(run, "eval_collisions");
  ASSERT_EQ(evals.size(), 7u);
  auto best = evals.front();
  for (const auto& e : evals) {
    if (e.second < best.second) best = e;
  }
  // The fewest collisions come later than the best return (600 with this learning rate).
  EXPECT_GT(best.first, 600);
  EXPECT_EQ(summary.final_eval["env_steps"], best.first);
  EXPECT_EQ(summary.final_eval["selected_by"]["select_metric"], "collisions");
  EXPECT_NEAR(summary.final_eval["selected_by"]["validation_score"].get<double>(), best.second, 1e-8);
  fs::remove_all(run);
}

// A run that crashed after its last update and before its checkpoint at 4000 resumes from 2000 and
// ends as the whole run did. With lr 3e-2 its best evaluation comes before 2000, so the resumed
// run must have kept it in its counters.
TEST(PolicySelection, AResumedRunChoosesAsAnUninterruptedOne) {
  const std::string whole = temp_dir("select_whole"), parts = temp_dir("select_parts");
  train_toml(kSelecting, {"algo_params.lr=3e-2"}, whole);
  fs::copy(whole, parts, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  for (const int64_t steps : {3000, 4000}) fs::remove_all(parts + "/checkpoints/" + train::checkpoint_name(steps));
  fs::remove(parts + "/eval.json");
  fs::remove(parts + "/eval_last.json");
  train::TrainOptions options;
  options.run_dir = parts;
  options.resume = true;
  train::train(train::load_resume_config(parts, {}), options);
  for (const char* file : {"/eval.json", "/eval_last.json"}) {
    auto a = nlohmann::json::parse(read_text(whole + file)), b = nlohmann::json::parse(read_text(parts + file));
    a.erase("checkpoint");
    b.erase("checkpoint");
    EXPECT_EQ(a, b) << file;
  }
  EXPECT_LT(nlohmann::json::parse(read_text(whole + "/eval.json"))["env_steps"].get<int64_t>(), 2000);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST(PolicySelection, NeedsHeldOutValidationSeeds) {
  auto message = [](const std::vector<std::string>& overrides) {
    try {
      config::parse_run_config(kSelecting, "select.toml", overrides);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"train.validation_seeds_from=-1"}).find("select_policy = \"best_validation\" needs "
                                                             "validation_seeds_from >= 0"),
            std::string::npos);
  EXPECT_NE(message({"train.eval_every=0"}).find("needs eval_every > 0"), std::string::npos);
  // 500 + 7 j meets 0, 1, ..., 9 nowhere; from 2 it meets seed 2 itself.
  EXPECT_NE(message({"train.validation_seeds_from=2"})
                .find("validation_seeds_from = 2: validation seed 2 is also a final-evaluation seed"),
            std::string::npos);
  EXPECT_NE(message({"train.validation_seeds_from=3", "train.validation_seeds_step=3"})
                .find("validation seed 3 is also"),
            std::string::npos);
  EXPECT_EQ(message({"train.validation_seeds_from=10"}), "no error");  // 10.. is past the 10 final seeds
  EXPECT_NE(message({"train.select_policy=first"}).find("select_policy"), std::string::npos);
  EXPECT_NE(message({"train.select_metric=r_bar"})
                .find("select_metric = \"r_bar\": env mpe/simple_spread reports no such episode metric (it has: "
                      "return, "),
            std::string::npos);
}

}  // namespace
}  // namespace covey::testing
