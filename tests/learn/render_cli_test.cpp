// covey render: a trained run's episodes (covey eval's, with the same flags) or fixed policies'
// on --env, in one self-contained page with the family's drawing; bad input exits 2 and leaves no
// page.
#include <gtest/gtest.h>

#include "tests/cli_support.h"

namespace covey::testing {
namespace {

const char* kRenderConfig = R"(
name = "spread"
algo = "ippo"
[env]
name = "mpe/simple_spread"
num_envs = 4
[algo_params]
rollout_steps = 25
epochs = 1
[model]
hidden = 16
[train]
total_env_steps = 200
eval_every = 0
final_eval_episodes = 0
torch_threads = 1
)";

using RenderCli = CliTest;

// The REPLAY object a page carries.
nlohmann::json replay_of(const std::string& html) {
  const auto at = html.find("const REPLAY = ");
  if (at == std::string::npos) return nullptr;
  const auto end = html.find(";\nconst DRAWINGS", at);
  return nlohmann::json::parse(html.substr(at + 15, end - at - 15));
}

TEST_F(RenderCli, ReplaysEvalsEpisodesOfATrainedRunWithItsFamilysDrawing) {
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(covey("train " + write("c.toml", std::string(kRenderConfig)) + " --run-dir " + run + " --quiet").code, 0);
  const std::string out = (dir_ / "replay.html").string();
  auto r = covey("render " + run + " --episodes 3 --seed 4 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out);
  EXPECT_NE(html.find("Chart.js v"), std::string::npos);  // inlined
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_NE(html.find("registerDrawing('mpe'"), std::string::npos);
  const nlohmann::json replay = replay_of(html);
  ASSERT_FALSE(replay.is_null());
  EXPECT_EQ(replay["family"], "mpe");
  ASSERT_EQ(replay["episodes"].size(), 3u);
  double mean = 0;
  for (const auto& e : replay["episodes"]) {
    EXPECT_EQ(e["frames"].size(), 26u);
    EXPECT_EQ(e["actions"].size(), 25u);
    mean += e["returns"]["agent"].get<double>() / 3;
  }
  // The same episodes as covey eval's with those flags.
  ASSERT_EQ(covey("eval " + run + " --episodes 3 --seed 4 --out " + (dir_ / "e.json").string()).code, 0);
  const auto eval = nlohmann::json::parse(slurp(dir_ / "e.json"));
  EXPECT_NEAR(eval["groups"]["agent"]["return_mean"].get<double>(), mean, 1e-9);
}

TEST_F(RenderCli, WithoutAPolicyFixedPoliciesOrAConstantActionAct) {
  const std::string out = (dir_ / "cacc.html").string();
  auto r = covey("render --env cacc/catchup --action 0 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json replay = replay_of(slurp(out));
  EXPECT_EQ(replay["family"], "cacc");
  const auto& e = replay["episodes"][0];
  EXPECT_EQ(e["frames"].size(), e["actions"].size() + 1);
  for (const auto& step : e["actions"]) EXPECT_EQ(step, nlohmann::json::array({0, 0, 0, 0, 0, 0, 0, 0}));
  // A family without a drawing of its own gets the generic one.
  r = covey("render --env toy/bandit --policy agent=noop --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  replay = replay_of(slurp(out));
  EXPECT_EQ(replay["family"], "toy");
  EXPECT_NE(replay["source"].get<std::string>().find("agent noop"), std::string::npos) << replay["source"];
  // The rescue board's frames carry what its drawing needs beyond the state.
  r = covey("render --env rescue/grid --param comm_metric=manhattan --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  replay = replay_of(slurp(out));
  EXPECT_EQ(replay["family"], "rescue");
  const auto& frame = replay["episodes"][0]["frames"][0];
  EXPECT_EQ(frame["comm_metric"], "manhattan");
  EXPECT_EQ(frame["observation_range"], 1);
  EXPECT_EQ(frame["maps"].size(), 3u);
}

TEST_F(RenderCli, BadInputExitsWithTwoAndWritesNoPage) {
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(covey("train " + write("c.toml", std::string(kRenderConfig)) + " --run-dir " + run + " --quiet").code, 0);
  const std::string out = " --out " + (dir_ / "replay.html").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {run + " --env mpe/simple_tag", "was trained on mpe/simple_spread, and --env names mpe/simple_tag"},
           {run + " --episodes 0", "--episodes 0 must be in [1, 100]"},
           {run + " --action 1", "--action is for --env without a target"},
           {run + " --param N=4", "differ from those"},
           {"--env cacc/catchup --action 4", "--action 4: group vehicle's actions are Discrete(4)"},
           {"--env mpe/simple_tag --policy prey=random", "which mpe/simple_tag does not have"},
           {"--env mpe/simple_tag --action 1 --policy agent=noop", "exclude each other"},
           {(dir_ / "nowhere").string(), "nowhere"},
           {"", "name a run or checkpoint directory"}}) {
    SCOPED_TRACE(c.args);
    const auto r = covey("render " + c.args + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "replay.html"));
  }
}

}  // namespace
}  // namespace covey::testing
