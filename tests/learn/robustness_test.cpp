// Safety robustness (covey/eval/robustness.h): perturbed actions and observations within their
// bounds, the true observations left to the env, rho 0 as plain evaluation, each safety rule,
// the Wilson interval, and the command's report and refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/eval/evaluate.h"
#include "covey/eval/robustness.h"
#include "covey/policy/actor.h"
#include "covey/policy/fixed_policy.h"
#include "tests/cli_support.h"

namespace covey::eval {
namespace {

std::vector<std::shared_ptr<policy::Actor>> fixed(const EnvSpec& spec, const std::string& name) {
  std::vector<std::shared_ptr<policy::Actor>> actors;
  for (const auto& g : spec.groups) actors.push_back(policy::scripted_actor(policy::make_fixed_policy(name, spec.name, g)));
  return actors;
}

TEST(Robustness, WilsonIntervalMatchesItsClosedForm) {
  auto [low, high] = wilson_interval(80, 100);
  EXPECT_NEAR(low, 0.7112, 1e-4);
  EXPECT_NEAR(high, 0.8666, 1e-4);
  std::tie(low, high) = wilson_interval(0, 50);
  EXPECT_EQ(low, 0.0);
  EXPECT_NEAR(high, 0.0714, 1e-4);
  std::tie(low, high) = wilson_interval(50, 50);
  EXPECT_NEAR(low, 0.9286, 1e-4);
  EXPECT_EQ(high, 1.0);
}

TEST(Robustness, RhoZeroIsThePlainEvaluation) {
  const EnvFactory factory("mpe/simple_spread", {{"N", "3"}});
  RobustnessOptions o;
  o.rhos = {0.0};
  o.on = {0.0, true, true};
  o.eval.episodes = 40;
  o.eval.num_envs = 7;
  o.eval.stochastic = true;
  const auto report = robustness_report(factory, [&] { return fixed(factory.spec(), "random"); }, o);
  const auto plain = eval_report(factory.spec(), evaluate(factory, fixed(factory.spec(), "random"), o.eval), o.eval);
  EXPECT_EQ(report["levels"][0]["groups"].dump(), plain["groups"].dump());
  EXPECT_EQ(report["levels"][0]["metrics"].dump(), plain["metrics"].dump());
  // Safe by simple_spread's rule: no collision in the episode.
  const EvalResult r = evaluate(factory, fixed(factory.spec(), "random"), o.eval);
  const auto& collisions = r.metrics[static_cast<size_t>(factory.spec().metric_index("collisions"))];
  const auto safe = std::count_if(collisions.begin(), collisions.end(), [](double c) { return c == 0.0; });
  EXPECT_EQ(report["levels"][0]["safe_episodes"].get<int64_t>(), safe);
  EXPECT_EQ(report["safety"]["rule"], "env");
}

TEST(Robustness, DiscreteActionsTurnRandomWithProbabilityRho) {
  // One-step bandit, the fixed policy always pulls arm 0, the best one: safe (rewarded) unless a
  // perturbation picked another arm, which happens with probability rho * 3/4.
  const EnvFactory factory("toy/bandit", {{"agents", "1"}, {"arms", "4"}, {"best_arm", "0"}});
  RobustnessOptions o;
  o.rhos = {0.0, 0.6, 1.0};
  o.rule = SafetyRule::kAnyPositive;
  o.eval.episodes = 4000;
  const auto report = robustness_report(factory, [&] { return fixed(factory.spec(), "noop"); }, o);
  EXPECT_EQ(report["levels"][0]["safe_rate"].get<double>(), 1.0);
  EXPECT_NEAR(report["levels"][1]["safe_rate"].get<double>(), 1.0 - 0.6 * 0.75, 0.025);
  EXPECT_NEAR(report["levels"][2]["safe_rate"].get<double>(), 0.25, 0.025);
  // return_positive reads the same episodes (one reward each) the same way.
  o.rule = SafetyRule::kReturnPositive;
  const auto by_return = robustness_report(factory, [&] { return fixed(factory.spec(), "noop"); }, o);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(by_return["levels"][i]["safe_episodes"], report["levels"][i]["safe_episodes"]);
  // A masked draw picks only legal actions, each about equally often.
  FastRandom rng(3);
  const uint8_t legal[5] = {0, 1, 0, 1, 1};
  std::map<int32_t, int> counts;
  for (int t = 0; t < 3000; ++t) ++counts[uniform_legal_action(legal, 5, rng)];
  EXPECT_EQ(counts.size(), 3u);
  for (int32_t a : {1, 3, 4}) EXPECT_NEAR(counts[a], 1000, 100) << a;
}

// Records what its group observed and acts like `inner`.
class ObservingActor final : public policy::Actor {
 public:
  explicit ObservingActor(std::shared_ptr<policy::Actor> inner) : inner_(std::move(inner)) {}
  void act(VectorEnv& env, int g, bool stochastic, std::vector<FastRandom>& rngs) override {
    seen_.assign(env.group(g).obs.begin(), env.group(g).obs.end());
    inner_->act(env, g, stochastic, rngs);
  }
  std::vector<float> seen_;

 private:
  std::shared_ptr<policy::Actor> inner_;
};

TEST(Robustness, PerturbationsStayInTheirBoundsAndLeaveTheEnvsTruth) {
  const EnvFactory factory("mpe/simple_spread",
                           {{"N", "3"}, {"continuous_actions", "true"}, {"comm_topology", "chain"}});
  const EnvSpec& spec = factory.spec();
  const AgentGroup& group = spec.groups[0];
  VectorEnv env(factory, 4, 9, 1, VectorEnv::SeedScheme::kPerEpisode);
  auto probe = std::make_shared<ObservingActor>(fixed(spec, "noop")[0]);
  const double rho = 0.2;
  auto actor = perturbed_actor(probe, {rho, true, true});
  std::vector<FastRandom> rngs;
  for (int k = 0; k < 4; ++k) rngs.emplace_back(100 + k);
  actor->start(env, 0);
  const std::vector<float> truth = env.group(0).obs;
  actor->act(env, 0, false, rngs);
  EXPECT_EQ(env.group(0).obs, truth) << "the env's buffer holds the true observations after acting";
  const int64_t d = group.obs_size();
  int moved = 0;
  for (size_t e = 0; e < truth.size(); ++e) {
    const double bound = rho * group.obs_scale[e % static_cast<size_t>(d)] + 1e-6;
    EXPECT_LE(std::fabs(probe->seen_[e] - truth[e]), bound) << e;
    if (group.obs_scale[e % static_cast<size_t>(d)] == 0.0f) {
      EXPECT_EQ(probe->seen_[e], truth[e]) << "a mask bit";
    }
    moved += probe->seen_[e] != truth[e];
  }
  EXPECT_GT(moved, static_cast<int>(truth.size()) / 2);
  // noop's Box action is the point nearest 0 (the Box is [0, 1]): perturbed by at most rho * 0.5, clipped.
  const float* a = env.box_actions(0);
  int nonzero = 0;
  for (int64_t i = 0; i < 4 * group.num_agents() * group.action_size(); ++i) {
    EXPECT_GE(a[i], 0.0f);
    EXPECT_LE(a[i], rho * 0.5 + 1e-6);
    nonzero += a[i] > 0.0f;
  }
  EXPECT_GT(nonzero, 0);
}

TEST(Robustness, AnEnvWithoutASafetyRuleNamesTheAlternatives) {
  const EnvFactory factory("mpe/simple_tag", {});
  RobustnessOptions o;
  o.eval.episodes = 2;
  try {
    robustness_report(factory, [&] { return fixed(factory.spec(), "random"); }, o);
    FAIL() << "simple_tag has no safety rule";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mpe/simple_tag defines no safety rule"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--safe return_positive or --safe any_positive"), std::string::npos);
  }
  EXPECT_THROW(parse_safety_rule("collisions"), InputError);
}

class RobustnessCli : public testing::CliTest {};

TEST_F(RobustnessCli, WritesItsReportAndRefusesBadFlagsWithoutAFile) {
  const std::string out = (dir_ / "r.json").string();
  auto r = covey("robustness --env cacc/catchup --rho 0,0.5 --on both --episodes 4 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(testing::slurp(out));
  ASSERT_EQ(report["levels"].size(), 2u);
  EXPECT_EQ(report["on"], "both");
  EXPECT_EQ(report["levels"][1]["rho"], 0.5);
  const std::string bad = (dir_ / "bad.json").string();
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--rho 0,x", "--rho: 'x' is not a number in [0, 1]"},
           {"--rho 2", "--rho: '2' is not a number in [0, 1]"},
           {"--on wheels", "--on 'wheels' is not one of actions|states|both"},
           {"--safe maybe", "--safe 'maybe' is not one of env|return_positive|any_positive"},
           {"--episodes 0", "--episodes"}}) {
    r = covey("robustness --env cacc/catchup " + args + " --out " + bad);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(bad)) << args;
  }
}

}  // namespace
}  // namespace covey::eval
