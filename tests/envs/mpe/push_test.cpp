// mpe/simple_push: spaces, observation layout (the goal-dependent colour) and rewards on
// hand-built states, the soft contact's symmetry, and the goal's validation.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

const char* kPushEnv = "mpe/simple_push";

TEST(SimplePush, SpacesAsTheReference) {
  const Space d = Space::discrete(5), b = Space::box(0, 1, {5});
  expect_groups(kPushEnv, {{"adversary", {"adversary_0"}, 8, d, b}, {"agent", {"agent_0"}, 19, d, b}});
}

// landmark_1 at (0.5, 0.5): agent_0 0.25 from it, the adversary 0.75.
nlohmann::json hand_built_push(const std::string& goal) {
  return state_of({entity("adversary_0", -0.25, 0.5, 0.25, -0.5), entity("agent_0", 0.5, 0.25, -0.125, 0.75),
                   entity("landmark_0", -0.5, -0.5), entity("landmark_1", 0.5, 0.5)},
                  goal);
}

TEST(SimplePush, ObservationLayout) {
  SingleEnv env(kPushEnv, {});
  load(env, hand_built_push("landmark_1"));
  expect_obs(env.obs("adversary_0"), {0.25, -0.5, -0.25, -1, 0.75, 0, 0.75, -0.25}, "adversary_0");
  // p_vel, goal relative, own colour (0.25 + 0.5 in channel goal + 1), landmarks relative,
  // landmark colours (0.1 + 0.8 in channel k + 1), the adversary relative.
  const double hi = 0.1 + 0.8;
  expect_obs(env.obs("agent_0"),
             {-0.125, 0.75, 0, 0.25, 0.25, 0.25, 0.75, -1, -0.75, 0, 0.25, 0.1, hi, 0.1, 0.1, 0.1, hi, -0.75, 0.25},
             "agent_0");
  load(env, hand_built_push("landmark_0"));
  const auto obs = env.obs("agent_0");
  expect_obs({obs.begin() + 2, obs.begin() + 7}, {-1, -0.75, 0.25, 0.75, 0.25}, "agent_0 with goal landmark_0");
}

TEST(SimplePush, RewardDependsOnTheGoal) {
  SingleEnv env(kPushEnv, {});
  auto state = hand_built_push("landmark_1");
  for (auto& e : state["entities"]) e["p_vel"] = {0.0, 0.0};
  load(env, state);
  step_all(env);
  EXPECT_EQ(env.reward("agent_0"), -0.25);
  // The nearest good agent's distance minus the adversary's own.
  EXPECT_EQ(env.reward("adversary_0"), 0.25 - 0.75);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0.25, 0.75, 0}));

  state["goal"] = "landmark_0";
  load(env, state);
  step_all(env);
  // landmark_0 at (-0.5, -0.5): agent_0 (1, 0.75) = 1.25 away, the adversary (0.25, 1).
  EXPECT_EQ(env.reward("agent_0"), -1.25);
  EXPECT_DOUBLE_EQ(env.reward("adversary_0"), 1.25 - std::sqrt(1.0625));
}

TEST(SimplePush, ContactForceIsEqualAndOpposite) {
  SingleEnv env(kPushEnv, {});
  // The agents (size 0.05 each) overlap: d = sqrt(0.03^2 + 0.04^2) = 0.05 < 0.1.
  load(env, state_of({entity("adversary_0", 0.2, 0.1), entity("agent_0", 0.23, 0.14), entity("landmark_0", 0.2, 0.1),
                      entity("landmark_1", 0.5, 0.5)},
                     "landmark_0"));
  step_all(env);
  const auto s = env.env->save_state()["entities"];
  const double v0x = s[0]["p_vel"][0], v0y = s[0]["p_vel"][1], v1x = s[1]["p_vel"][0], v1y = s[1]["p_vel"][1];
  EXPECT_EQ(v0x, -v1x);
  EXPECT_EQ(v0y, -v1y);
  // force * dt = 100 * (0.1 - d) * dt along (p_adversary - p_agent) / d; landmarks don't collide.
  EXPECT_NEAR(v0x, -0.03 / 0.05 * 100 * 0.05 * 0.1, 1e-9);
  EXPECT_NEAR(v0y, -0.04 / 0.05 * 100 * 0.05 * 0.1, 1e-9);
  EXPECT_EQ(env.outputs.metrics[2], 1.0) << "one contact step";
}

TEST(SimplePush, BadStatesRejected) { expect_bad_states_rejected(kPushEnv, true); }

}  // namespace
}  // namespace covey::testing::mpe
