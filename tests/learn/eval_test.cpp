// Evaluation: every episode is fixed by (seed, episode number), whatever the number of envs.
#include <gtest/gtest.h>

#include "covey/eval/evaluate.h"
#include "covey/nn/actor_critic.h"

namespace covey::eval {
namespace {

std::vector<std::shared_ptr<policy::Actor>> spread_actors(const EnvSpec& spec) {
  torch::manual_seed(7);
  nn::ActorCriticOptions o;
  o.num_agents = spec.groups[0].num_agents();
  o.obs_size = spec.groups[0].obs_size();
  o.state_size = spec.state_size();
  o.action_space = spec.groups[0].action_space;
  o.hidden = 16;
  nn::GroupActorCritic model(o);
  // A policy far from uniform, so greedy and stochastic actions differ.
  torch::NoGradGuard no_grad;
  for (auto& p : model->actor()->parameters()) p.normal_(0, 1);
  return {policy::model_actor(model, torch::kCPU)};
}

void expect_same_episodes(const EvalResult& a, const EvalResult& b) {
  ASSERT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.group_returns, b.group_returns);
  EXPECT_EQ(a.metrics, b.metrics);
}

TEST(Evaluate, EpisodesDoNotDependOnTheNumberOfEnvs) {
  const EnvFactory factory("mpe/simple_spread", {});
  const auto actors = spread_actors(factory.spec());
  for (bool stochastic : {false, true}) {
    EvalOptions o;
    o.episodes = 9;
    o.seed = 4;
    o.stochastic = stochastic;
    o.num_envs = 1;
    const auto one = evaluate(factory, actors, o);
    o.num_envs = 4;
    const auto four = evaluate(factory, actors, o);
    o.num_envs = 50;
    o.threads = 2;
    const auto many = evaluate(factory, actors, o);
    expect_same_episodes(one, four);
    expect_same_episodes(one, many);
  }
}

TEST(Evaluate, SeedsChangeTheEpisodesAndGreedyDiffersFromSampling) {
  const EnvFactory factory("mpe/simple_spread", {});
  const auto actors = spread_actors(factory.spec());
  EvalOptions o;
  o.episodes = 6;
  const auto base = evaluate(factory, actors, o);
  o.seed = 1;
  EXPECT_NE(evaluate(factory, actors, o).group_returns, base.group_returns);
  o.seed = 0;
  o.stochastic = true;
  EXPECT_NE(evaluate(factory, actors, o).group_returns, base.group_returns);
}

TEST(Evaluate, ReportFollowsTheDocumentedShape) {
  const EnvFactory factory("toy/bandit", {});
  const auto noop = policy::scripted_actor(make_scripted_policy("noop"));  // always arm 0: return 0
  EvalOptions o;
  o.episodes = 5;
  const auto report = eval_report(factory.spec(), evaluate(factory, {noop}, o), o);
  EXPECT_EQ(report["env"], "toy/bandit");
  EXPECT_EQ(report["episodes"], 5);
  EXPECT_EQ(report["groups"]["agent"]["return_mean"], 0.0);
  EXPECT_EQ(report["groups"]["agent"]["return_ci95"].size(), 2u);
  EXPECT_EQ(report["metrics"]["best_action"]["mean"], 0.0);
  EXPECT_NE(report["return_definition"].get<std::string>().find("sum of its rewards"), std::string::npos);
}

}  // namespace
}  // namespace covey::eval

namespace covey::eval {
namespace {

TEST(Evaluate, RecurrentEpisodesDoNotDependOnTheNumberOfEnvs) {
  const EnvFactory factory("mpe/simple_spread", {});
  torch::manual_seed(9);
  nn::ActorCriticOptions o;
  o.num_agents = 3;
  o.obs_size = 18;
  o.state_size = factory.spec().state_size();
  o.action_space = Space::discrete(5);
  o.hidden = 16;
  o.recurrent = true;
  nn::GroupActorCritic model(o);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : model->actor_parameters()) p.normal_(0, 1);
  }
  const auto a = policy::model_actor(model, torch::kCPU);
  EvalOptions options;
  options.episodes = 5;
  options.num_envs = 1;
  const auto one = evaluate(factory, {a}, options);
  options.num_envs = 3;
  const auto three = evaluate(factory, {a}, options);
  EXPECT_EQ(one.group_returns, three.group_returns);
}

}  // namespace
}  // namespace covey::eval
