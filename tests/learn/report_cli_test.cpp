// covey report on trained runs: one self-contained page (Chart.js inlined, no request to make)
// holding each configuration's curves and final evaluation; bad input exits 2 and leaves no page.
#include <gtest/gtest.h>

#include "tests/cli_support.h"

namespace covey::testing {
namespace {

const char* kReportConfig = R"(
name = "bandit"
algo = "ippo"
[env]
name = "toy/bandit"
num_envs = 4
[algo_params]
rollout_steps = 4
[train]
total_env_steps = 256
log_every = 32
eval_every = 128
eval_episodes = 8
final_eval_episodes = 16
torch_threads = 1
)";

using ReportCli = CliTest;

TEST_F(ReportCli, WritesOneSelfContainedPageOfEveryConfiguration) {
  const std::string config = write("c.toml", std::string(kReportConfig));
  std::string runs;
  for (const std::string name : {"s0", "s1", "lr"}) {
    const std::string dir = (dir_ / name).string();
    const std::string extra = name == "s1" ? " --set seed=1" : name == "lr" ? " --set algo_params.lr=0.01" : "";
    // Every run logs its episodes too (episodes.csv) but the second seed's loses the file.
    ASSERT_EQ(covey("train " + config + " --run-dir " + dir + extra + " --set train.episode_log=true --quiet").code, 0);
    if (name == "s1") fs::remove(fs::path(dir) / "episodes.csv");
    runs += " " + dir;
  }
  const std::string out = (dir_ / "report.html").string();
  auto r = covey("report" + runs + " --out " + out + " --points 20");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 runs, 2 configurations"), std::string::npos) << r.out;
  const std::string html = slurp(out);
  EXPECT_NE(html.find("Chart.js v"), std::string::npos);  // inlined
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  const auto at = html.find("const REPORT = ");
  ASSERT_NE(at, std::string::npos);
  const auto end = html.find(";</script>", at);
  const auto report = nlohmann::json::parse(html.substr(at + 15, end - at - 15));
  ASSERT_EQ(report["configs"].size(), 2u);
  EXPECT_EQ(report["configs"][0]["runs"].size(), 2u);
  EXPECT_EQ(report["configs"][1]["differs"], nlohmann::json({"algo_params.lr = 0.01"}));
  bool eval_curve = false, episode_curve = false;
  for (const auto& ch : report["charts"]) {
    EXPECT_EQ(ch["lines"][0]["x"].size(), 20u);
    eval_curve |= ch["title"] == "agent return (greedy evaluation)" && ch["x"] == "env-steps";
    if (ch["title"] == "agent return (training episodes)" && ch["x"] == "training episodes (means over blocks of 25)") {
      episode_curve = true;
      ASSERT_EQ(ch["lines"].size(), 2u);
      EXPECT_EQ(ch["lines"][0]["runs"], 1);  // the runs that have episodes.csv
      EXPECT_EQ(ch["lines"][0]["x"][0], 25.0);  // the first block's end: 256 one-step episodes in blocks of 25
      EXPECT_EQ(ch["lines"][0]["x"][19], 250.0);
    }
  }
  EXPECT_TRUE(eval_curve);
  EXPECT_TRUE(episode_curve);
  EXPECT_EQ(report["final"][0]["figure"], "agent return");
  EXPECT_EQ(report["final"][0]["runs"], 2);
  EXPECT_EQ(report["final"][0]["episodes"], 16);
  EXPECT_EQ(report["throughput"].size(), 3u);
}

TEST_F(ReportCli, BadInputExitsWithTwoAndWritesNoPage) {
  const std::string out = (dir_ / "report.html").string();
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(covey("train " + write("c.toml", std::string(kReportConfig)) + " --run-dir " + run + " --quiet").code, 0);
  std::ofstream(fs::path(run) / "metrics.csv", std::ios::app) << "512,x\n";
  auto r = covey("report " + run + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("metrics.csv:"), std::string::npos) << r.err;
  fs::remove(fs::path(run) / "metrics.csv");
  r = covey("report " + run + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("metrics.csv: cannot read it"), std::string::npos) << r.err;
  r = covey("report " + (dir_ / "nowhere").string() + " --out " + out);
  EXPECT_EQ(r.code, 2);
  const std::string logged = (dir_ / "logged").string();
  ASSERT_EQ(covey("train " + write("c.toml", std::string(kReportConfig)) + " --run-dir " + logged +
                  " --set train.episode_log=true --quiet").code, 0);
  r = covey("report " + logged + " --out " + out + " --episode-block 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--episode-block 0 must be in [1, 1000000]"), std::string::npos) << r.err;
  std::ofstream(fs::path(logged) / "episodes.csv", std::ios::app) << "3,x\n";
  r = covey("report " + logged + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("episodes.csv:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReportCli, RunsMeasuredByRobustnessDrawTheirShareOfSafeEpisodes) {
  const std::string config = write("c.toml", std::string(kReportConfig));
  std::string runs;
  for (const std::string seed : {"0", "1"}) {
    const std::string dir = (dir_ / ("s" + seed)).string();
    ASSERT_EQ(covey("train " + config + " --run-dir " + dir + " --set seed=" + seed + " --quiet").code, 0);
    const auto r = covey("robustness " + dir + " --rho 0,0.5,1 --safe any_positive --episodes 40");
    ASSERT_EQ(r.code, 0) << r.err;
    runs += " " + dir;
  }
  const std::string out = (dir_ / "report.html").string();
  ASSERT_EQ(covey("report" + runs + " --out " + out).code, 0);
  const std::string html = slurp(out);
  const auto at = html.find("const REPORT = ");
  const auto report = nlohmann::json::parse(html.substr(at + 15, html.find(";</script>", at) - at - 15));
  nlohmann::json robustness;
  for (const auto& ch : report["charts"]) {
    if (ch["x"] == "rho (perturbation size)") robustness = ch;
  }
  ASSERT_FALSE(robustness.is_null());
  EXPECT_EQ(robustness["title"], "safety robustness: share of safe episodes (actions perturbed; safe by any_positive)");
  const auto& line = robustness["lines"][0];
  EXPECT_EQ(line["runs"], 2);
  EXPECT_EQ(line["x"], nlohmann::json({0.0, 0.5, 1.0}));
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_LE(line["low"][i].get<double>(), line["mean"][i].get<double>());
    EXPECT_GE(line["high"][i].get<double>(), line["mean"][i].get<double>());
    EXPECT_GE(line["low"][i].get<double>(), 0.0);
    EXPECT_LE(line["high"][i].get<double>(), 1.0);
  }
  // A damaged file names itself and its field, and no page is written.
  std::ofstream(dir_ / "s1" / "robustness.json") << R"({"on": "actions", "safety": {"rule": "env"}, "levels": [{"rho": 0}]})";
  const std::string none = (dir_ / "none.html").string();
  const auto r = covey("report" + runs + " --out " + none);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robustness.json: levels[0].safe_rate is missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(none));
}

}  // namespace
}  // namespace covey::testing
