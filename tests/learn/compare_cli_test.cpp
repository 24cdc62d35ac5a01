// covey compare on run directories made by hand (a resolved config.toml and an eval.json each):
// grouping by configuration, the figures it reads, its three formats, and the bad input it
// refuses with exit code 2, leaving no file at --out.
#include <gtest/gtest.h>

#include "covey/config/run_config.h"
#include "tests/cli_support.h"

namespace covey::testing {
namespace {

class CompareCli : public CliTest {
 protected:
  // A finished run of mappo on ENV with seed SEED (and config changes SETS) whose evaluation
  // gave RETURN to every group and COLLISIONS per episode.
  std::string run(const std::string& name, int seed, double ret, double collisions,
                  const std::vector<std::string>& sets = {}, const std::string& env = "mpe/simple_spread") const {
    const fs::path dir = dir_ / name;
    fs::create_directories(dir);
    auto c = config::parse_run_config("name = \"spread\"\nalgo = \"mappo\"\n[env]\nname = \"" + env + "\"\n", "c.toml", sets);
    c.seed = static_cast<uint64_t>(seed);
    std::ofstream(dir / "config.toml") << c.to_toml();
    nlohmann::json groups;
    for (const auto& [g, _] : c.group_policy) groups[g] = {{"return_mean", ret}};
    std::ofstream(dir / "eval.json") << nlohmann::json{{"groups", groups}, {"metrics", {{"collisions", {{"mean", collisions}}}}}}.dump();
    return dir.string();
  }
};

TEST_F(CompareCli, GroupsRunsByConfigurationAndComparesThem) {
  std::string dirs;
  const double base[] = {-14.0, -14.4, -13.8}, tuned[] = {-13.0, -13.5, -14.1};
  for (int s = 0; s < 3; ++s) {
    dirs += " " + run("base" + std::to_string(s), s, base[s], 1.0 + s);
    dirs += " " + run("tuned" + std::to_string(s), s, tuned[s], 0.5, {"algo_params.lr=0.001"});
  }
  auto r = covey("compare" + dirs + " --format json --out " + (dir_ / "c.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("with fewer than 5 seeds"), std::string::npos) << r.err;
  const auto c = nlohmann::json::parse(slurp(dir_ / "c.json"));
  ASSERT_EQ(c["configs"].size(), 2u);
  EXPECT_EQ(c["configs"][0]["label"], "spread");
  EXPECT_EQ(c["configs"][1]["label"], "spread #2");
  EXPECT_EQ(c["configs"][0]["runs"].size(), 3u);
  EXPECT_NEAR(c["configs"][0]["mean"]["value"].get<double>(), -14.066666666666666, 1e-12);
  EXPECT_NEAR(c["configs"][1]["mean"]["value"].get<double>(), -13.533333333333333, 1e-12);
  EXPECT_EQ(c["configs"][1]["differs"], nlohmann::json({"algo_params.lr = 0.001"}));
  // tuned over base: -13.0 and -13.5 beat all three, -14.1 only -14.4: 7 of 9 pairs.
  const auto& poi = c["probability_of_improvement"];
  ASSERT_EQ(poi.size(), 2u);
  EXPECT_EQ(poi[1]["config"], "spread #2");
  EXPECT_NEAR(poi[1]["value"].get<double>(), 7.0 / 9.0, 1e-12);
  EXPECT_NEAR(poi[0]["value"].get<double>(), 2.0 / 9.0, 1e-12);
  EXPECT_EQ(c["bootstrap"]["resamples"], 2000);

  r = covey("compare" + dirs + " --metric collisions --format csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mean,spread,,2,"), std::string::npos) << r.out;      // collisions 1, 2, 3
  EXPECT_NE(r.out.find("mean,spread #2,,0.5,"), std::string::npos) << r.out;
  r = covey("compare" + dirs + " --metric return/agent");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| spread | 3 | -14.07 ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Probability of improvement"), std::string::npos) << r.out;
}

TEST_F(CompareCli, BadInputExitsWithTwoNamingTheFileAndLeavesNoOutput) {
  const std::string a = run("a", 0, -14, 1), out = (dir_ / "out.md").string();
  auto r = covey("compare " + a + " " + run("tag", 0, 5, 1, {}, "mpe/simple_tag") + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give runs of one env"), std::string::npos) << r.err;
  r = covey("compare " + a + " --metric tags --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no metric 'tags' (it has return, return/agent, collisions)"), std::string::npos) << r.err;
  const std::string unfinished = run("unfinished", 1, -14, 1);
  fs::remove(fs::path(unfinished) / "eval.json");
  r = covey("compare " + a + " " + unfinished + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unfinished/eval.json: missing"), std::string::npos) << r.err;
  const std::string corrupt = run("corrupt", 1, -14, 1);
  std::ofstream(fs::path(corrupt) / "eval.json") << "{\"groups\": {\"agent\": {\"return_mean\": \"x\"";
  r = covey("compare " + corrupt + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("corrupt/eval.json"), std::string::npos) << r.err;
  r = covey("compare " + (dir_ / "nowhere").string() + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a run directory"), std::string::npos) << r.err;
  r = covey("compare " + a + " --format xml --out " + out);
  EXPECT_EQ(r.code, 2);
  r = covey("compare " + a + " --resamples 10 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace covey::testing
