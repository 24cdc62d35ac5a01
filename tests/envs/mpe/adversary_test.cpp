// mpe/simple_adversary: spaces, observation layout and rewards on hand-built states for either
// goal, and the goal's validation.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

const char* kAdversaryEnv = "mpe/simple_adversary";

TEST(SimpleAdversary, SpacesAsTheReference) {
  const Space d = Space::discrete(5), b = Space::box(0, 1, {5});
  expect_groups(kAdversaryEnv, {{"adversary", {"adversary_0"}, 8, d, b}, {"agent", {"agent_0", "agent_1"}, 10, d, b}});
  expect_groups(kAdversaryEnv, {{"adversary", {"adversary_0"}, 12, d, b}, {"agent", {"agent_0", "agent_1", "agent_2"}, 14, d, b}},
                {{"N", "3"}});
}

// landmark_1 at (0.5, 0.5): the adversary 0.75 from it, agent_0 0.25, agent_1 0.125.
nlohmann::json hand_built_adversary(const std::string& goal) {
  return state_of({entity("adversary_0", 0.5, -0.25, 0.5, 0.5), entity("agent_0", 0.25, 0.5),
                   entity("agent_1", 0.5, 0.625), entity("landmark_0", -0.5, -0.5), entity("landmark_1", 0.5, 0.5)},
                  goal);
}

TEST(SimpleAdversary, ObservationLayout) {
  SingleEnv env(kAdversaryEnv, {});
  load(env, hand_built_adversary("landmark_1"));
  // Adversary: landmarks relative, other agents relative; no velocity, no goal.
  expect_obs(env.obs("adversary_0"), {-1, -0.25, 0, 0.75, -0.25, 0.75, 0, 0.875}, "adversary_0");
  // Good agent: the goal relative first, then landmarks and other agents (adversary first).
  expect_obs(env.obs("agent_0"), {0.25, 0, -0.75, -1, 0.25, 0, 0.25, -0.75, 0.25, 0.125}, "agent_0");
  load(env, hand_built_adversary("landmark_0"));
  expect_obs(env.obs("agent_1"), {-1, -1.125, -1, -1.125, 0, -0.125, 0, -0.875, -0.25, -0.125}, "agent_1");
}

TEST(SimpleAdversary, RewardDependsOnTheGoal) {
  SingleEnv env(kAdversaryEnv, {});
  auto state = hand_built_adversary("landmark_1");
  state["entities"][0]["p_vel"] = {0.0, 0.0};
  load(env, state);
  step_all(env);
  EXPECT_EQ(env.reward("adversary_0"), -0.75);
  // -(nearest good agent's distance) + adversary's distance, shared by the good agents.
  EXPECT_EQ(env.reward("agent_0"), -0.125 + 0.75);
  EXPECT_EQ(env.reward("agent_1"), -0.125 + 0.75);
  // good_goal_dist, adversary_goal_dist, good_success (0.125 < 0.16), adversary_success.
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0.125, 0.75, 1, 0}));

  state["goal"] = "landmark_0";
  load(env, state);
  step_all(env);
  // landmark_0 at (-0.5, -0.5): adversary (1, 0.25) away, agent_0 (0.75, 1) = 1.25, agent_1 (1, 1.125).
  EXPECT_DOUBLE_EQ(env.reward("adversary_0"), -std::sqrt(1.0625));
  EXPECT_DOUBLE_EQ(env.reward("agent_1"), -1.25 + std::sqrt(1.0625));
  EXPECT_EQ(env.outputs.metrics[2], 0.0);
}

TEST(SimpleAdversary, GoalSavedByName) {
  SingleEnv env(kAdversaryEnv, {});
  load(env, hand_built_adversary("landmark_1"));
  EXPECT_EQ(env.env->save_state()["goal"], "landmark_1");
  // Reset draws the goal uniformly: over a few seeds both landmarks occur.
  std::set<std::string> goals;
  for (uint64_t seed = 0; seed < 32; ++seed) {
    env.reset(seed);
    goals.insert(env.env->save_state()["goal"].get<std::string>());
  }
  EXPECT_EQ(goals, (std::set<std::string>{"landmark_0", "landmark_1"}));
}

TEST(SimpleAdversary, BadStatesRejected) { expect_bad_states_rejected(kAdversaryEnv, true); }

}  // namespace
}  // namespace covey::testing::mpe
