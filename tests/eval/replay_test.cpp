// Replays: the episodes covey render draws are covey eval's episodes, frame by frame the world an
// env stepped with the recorded actions goes through, the last frame included.
#include <gtest/gtest.h>

#include "covey/core/random.h"
#include "covey/env/scripted_policy.h"
#include "covey/eval/replay.h"

namespace covey::eval {
namespace {

TEST(EpisodeReplay, EpisodesAreEvalsEpisodesAndEveryFrameIsTheWorldAfterItsStep) {
  const EnvFactory factory("mpe/simple_tag", {});
  const EnvSpec& spec = factory.spec();
  std::vector<std::shared_ptr<policy::Actor>> actors;
  for (size_t g = 0; g < spec.groups.size(); ++g) actors.push_back(policy::scripted_actor(make_scripted_policy("random")));
  EvalOptions o;
  o.episodes = 3;
  o.seed = 5;
  o.num_envs = 2;  // a batch, with an episode past the last counted one under way at the end
  const Replay replay = record_replay(factory, actors, o);
  o.num_envs = 1;
  const EvalResult eval = evaluate(factory, actors, o);
  EXPECT_EQ(replay.result.group_returns, eval.group_returns);
  EXPECT_EQ(replay.result.metrics, eval.metrics);

  ASSERT_EQ(replay.agents.size(), 4u);
  EXPECT_EQ(replay.agents[3], nlohmann::json({{"name", "agent_0"}, {"group", "agent"}}));
  ASSERT_EQ(replay.episodes.size(), 3u);
  for (int64_t j = 0; j < 3; ++j) {
    SCOPED_TRACE("episode " + std::to_string(j));
    const nlohmann::json& e = replay.episodes[static_cast<size_t>(j)];
    EXPECT_EQ(e["episode"], j);
    const size_t steps = e["actions"].size();
    ASSERT_EQ(steps, static_cast<size_t>(spec.episode_limit));
    ASSERT_EQ(e["frames"].size(), steps + 1);
    ASSERT_EQ(e["rewards"].size(), steps);
    ASSERT_EQ(e["metrics"].size(), steps);
    // The same episode, stepped by hand from eval's start with the recorded actions.
    auto env = factory.make();
    EnvOutputs out(spec);
    EnvActions actions(spec);
    env->reset(derive_seed(5, static_cast<uint64_t>(j)), out.slot);
    EXPECT_EQ(env->frame(), e["frames"][0]);
    std::vector<double> group_return(spec.groups.size(), 0.0);
    for (size_t t = 0; t < steps; ++t) {
      size_t agent = 0;
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        for (int64_t i = 0; i < spec.groups[g].num_agents(); ++i) {
          actions.discrete[g][static_cast<size_t>(i)] = e["actions"][t][agent++].get<int32_t>();
        }
      }
      env->step(actions.slot, out.slot);
      ASSERT_EQ(env->frame(), e["frames"][t + 1]) << "frame " << t + 1;
      agent = 0;
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        double sum = 0;
        for (int64_t i = 0; i < spec.groups[g].num_agents(); ++i) {
          EXPECT_EQ(out.groups[g].reward[static_cast<size_t>(i)], e["rewards"][t][agent++].get<double>());
          sum += out.groups[g].reward[static_cast<size_t>(i)];
        }
        group_return[g] += sum / static_cast<double>(spec.groups[g].num_agents());
      }
      EXPECT_EQ(std::vector<double>(out.metrics), e["metrics"][t].get<std::vector<double>>());
    }
    EXPECT_EQ(out.episode_end, 1);
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      EXPECT_DOUBLE_EQ(e["returns"][spec.groups[g].name].get<double>(), eval.group_returns[g][static_cast<size_t>(j)]);
      EXPECT_NEAR(group_return[g], eval.group_returns[g][static_cast<size_t>(j)], 1e-9);
    }
  }
}

}  // namespace
}  // namespace covey::eval
