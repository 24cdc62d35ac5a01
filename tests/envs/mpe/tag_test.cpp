// mpe/simple_tag: spaces, observation layout and rewards (tags, boundary penalty) on hand-built
// states, and the entity names a state must give.
#include <gtest/gtest.h>

#include <cmath>

#include "covey/envs/mpe/simple_tag.h"
#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

const char* kTagEnv = "mpe/simple_tag";

TEST(SimpleTag, SpacesAsTheReference) {
  const Space d = Space::discrete(5), b = Space::box(0, 1, {5});
  expect_groups(kTagEnv, {{"adversary", {"adversary_0", "adversary_1", "adversary_2"}, 16, d, b},
                       {"agent", {"agent_0"}, 14, d, b}});
  // Two good agents: each also sees the other's velocity.
  SingleEnv two(kTagEnv, {{"num_good", "2"}, {"num_obstacles", "1"}});
  EXPECT_EQ(two.env->spec().groups[0].obs_size(), 4 + 2 + 8 + 4);
  EXPECT_EQ(two.env->spec().groups[1].obs_size(), 4 + 2 + 8 + 2);
}

// agent_0 near the right edge, touched by adversary_0 and adversary_1; adversary_2 far away.
nlohmann::json hand_built_tag(double agent_x, double agent_y) {
  return state_of({entity("adversary_0", agent_x, agent_y + 0.0625), entity("adversary_1", agent_x - 0.0625, agent_y),
                   entity("adversary_2", -0.5, -0.75, 0.25, 0.5), entity("agent_0", agent_x, agent_y, -0.5, 0.125),
                   entity("landmark_0", -0.5, 0.5), entity("landmark_1", 0.5, -0.5)});
}

TEST(SimpleTag, ObservationLayout) {
  SingleEnv env(kTagEnv, {});
  load(env, hand_built_tag(0.9375, 0));
  // p_vel, p_pos, obstacles relative, other agents relative, other good agents' p_vel.
  expect_obs(env.obs("adversary_2"),
             {0.25, 0.5, -0.5, -0.75, 0, 1.25, 1, 0.25, 1.4375, 0.8125, 1.375, 0.75, 1.4375, 0.75, -0.5, 0.125},
             "adversary_2");
  expect_obs(env.obs("agent_0"),
             {-0.5, 0.125, 0.9375, 0, -1.4375, 0.5, -0.4375, -0.5, 0, 0.0625, -0.0625, 0, -1.4375, -0.75},
             "agent_0");
}

TEST(SimpleTag, RewardCountsTagsAndBoundary) {
  SingleEnv env(kTagEnv, {});
  auto state = hand_built_tag(0.9375, 0);
  for (auto& e : state["entities"]) e["p_vel"] = {0.0, 0.0};
  load(env, state);
  step_all(env);
  // Two adversaries touch agent_0 (0.0625 < 0.075 + 0.05); |x| = 0.9375 costs (0.9375 - 0.9) * 10.
  EXPECT_NEAR(env.reward("agent_0"), -20 - 0.375, 1e-12);
  for (const char* a : {"adversary_0", "adversary_1", "adversary_2"}) EXPECT_EQ(env.reward(a), 20.0) << a;
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{2, 0}));

  load(env, state_of({entity("adversary_0", 0, 0), entity("adversary_1", 0.5, 0), entity("adversary_2", -0.5, 0),
                      entity("agent_0", 0, 1.25), entity("landmark_0", -0.5, 0.5), entity("landmark_1", 0.5, -0.5)}));
  step_all(env);
  EXPECT_DOUBLE_EQ(env.reward("agent_0"), -std::exp(0.5)) << "beyond 1: min(exp(2x - 2), 10)";
  EXPECT_EQ(env.reward("adversary_0"), 0.0);
}

TEST(SimpleTag, BoundaryPenalty) {
  EXPECT_EQ(covey::mpe::boundary_penalty(0.5), 0.0);
  EXPECT_NEAR(covey::mpe::boundary_penalty(0.95), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(covey::mpe::boundary_penalty(1.25), std::exp(0.5));
  EXPECT_EQ(covey::mpe::boundary_penalty(3.0), 10.0);
}

TEST(SimpleTag, BadStatesRejected) { expect_bad_states_rejected(kTagEnv, false); }

}  // namespace
}  // namespace covey::testing::mpe
