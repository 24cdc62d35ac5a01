// mpe/simple_spread: spaces, observation layout and reward on hand-built states, the soft
// contact's symmetry, the entity names a state must give, and its episode metrics.
#include <gtest/gtest.h>

#include <cmath>

#include "covey/core/error.h"
#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

const char* kSpreadEnv = "mpe/simple_spread";

TEST(SimpleSpread, SpacesAsTheReference) {
  const Space d = Space::discrete(5), b = Space::box(0, 1, {5});
  expect_groups(kSpreadEnv, {{"agent", {"agent_0", "agent_1", "agent_2"}, 18, d, b}});
  EXPECT_EQ(SingleEnv(kSpreadEnv, {}).env->spec().episode_limit, 25);
  SingleEnv five(kSpreadEnv, {{"N", "5"}});
  EXPECT_EQ(five.env->spec().groups[0].obs_size(), 30);
}

// agent_0 and agent_1 overlap (0.25 apart, sizes 0.15 each); agent_2 is alone.
nlohmann::json hand_built_spread() {
  auto a0 = entity("agent_0", 0, 0, 0.5, -0.25);
  auto a1 = entity("agent_1", 0.25, 0);
  auto a2 = entity("agent_2", 1, 1);
  a1["c"] = {0.5, 0.75};  // silent agents' c is observed as stored, and zeroed by the next step
  return state_of({a0, a1, a2, entity("landmark_0", 0, 0.5), entity("landmark_1", 1, 0.75),
                   entity("landmark_2", -0.75, 0)});
}

TEST(SimpleSpread, ObservationLayout) {
  SingleEnv env(kSpreadEnv, {});
  load(env, hand_built_spread());
  // p_vel, p_pos, landmarks relative, other agents relative, other agents' c.
  expect_obs(env.obs("agent_0"),
             {0.5, -0.25, 0, 0, 0, 0.5, 1, 0.75, -0.75, 0, 0.25, 0, 1, 1, 0.5, 0.75, 0, 0}, "agent_0");
  expect_obs(env.obs("agent_1"),
             {0, 0, 0.25, 0, -0.25, 0.5, 0.75, 0.75, -1, 0, -0.25, 0, 0.75, 1, 0, 0, 0, 0}, "agent_1");
}

TEST(SimpleSpread, RewardMixesCoverageAndCollisions) {
  SingleEnv env(kSpreadEnv, {});
  auto state = hand_built_spread();
  state["entities"][0]["p_vel"] = {0.0, 0.0};  // zero velocities: a no-op step keeps positions
  load(env, state);
  step_all(env);
  // Nearest agents: landmark_0 0.5 (agent_0), landmark_1 0.25 (agent_2), landmark_2 0.75
  // (agent_0): global -1.5. agent_0 and agent_1 collide: local -1 each. 0.5 * global + 0.5 * local.
  EXPECT_DOUBLE_EQ(env.reward("agent_0"), -1.25);
  EXPECT_DOUBLE_EQ(env.reward("agent_1"), -1.25);
  EXPECT_DOUBLE_EQ(env.reward("agent_2"), -0.75);
  // Metrics: one colliding pair, no landmark within 0.1, nearest distances summing to 1.5.
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{1, 0, 1.5}));
  SingleEnv local(kSpreadEnv, {{"local_ratio", "1"}});
  load(local, state);
  step_all(local);
  EXPECT_DOUBLE_EQ(local.reward("agent_2"), 0.0);
}

TEST(SimpleSpread, ContactForceIsEqualAndOpposite) {
  SingleEnv env(kSpreadEnv, {});
  // agent_0 and agent_1 overlap on a diagonal: d = sqrt(0.125^2 + 0.25^2) < 0.3.
  load(env, state_of({entity("agent_0", 0, 0), entity("agent_1", 0.125, 0.25), entity("agent_2", -1, -1),
                      entity("landmark_0", 0, 0.5), entity("landmark_1", 1, 0.75), entity("landmark_2", -0.75, 0)}));
  step_all(env);
  const auto s = env.env->save_state()["entities"];
  const double v0x = s[0]["p_vel"][0], v0y = s[0]["p_vel"][1], v1x = s[1]["p_vel"][0], v1y = s[1]["p_vel"][1];
  EXPECT_EQ(v0x, -v1x);
  EXPECT_EQ(v0y, -v1y);
  EXPECT_EQ(s[2]["p_vel"][0].get<double>(), 0.0) << "agent_2 is out of reach";
  // Velocity after one step = force * dt, force = 100 * penetration along (p0 - p1) / d, with
  // penetration = logaddexp(0, (0.3 - d) / 1e-3) * 1e-3, about 0.3 - d this deep.
  const double d = std::sqrt(0.125 * 0.125 + 0.25 * 0.25);
  const double magnitude = 100 * (0.3 - d) * 0.1;
  EXPECT_NEAR(v0x, -0.125 / d * magnitude, 1e-9);
  EXPECT_NEAR(v0y, -0.25 / d * magnitude, 1e-9);
  // Positions move with the old (zero) velocity.
  EXPECT_EQ(s[0]["p_pos"], nlohmann::json({0.0, 0.0}));
}

TEST(SimpleSpread, BadStatesRejected) { expect_bad_states_rejected(kSpreadEnv, false); }

}  // namespace
}  // namespace covey::testing::mpe

namespace covey::testing {
namespace {

TEST(SimpleSpread, EpisodeMetricsTravelInTheState) {
  SingleEnv env("mpe/simple_spread", {});
  env.reset(5);
  nlohmann::json state = env.env->save_state();
  EXPECT_EQ(state["metrics"], (nlohmann::json{{"collisions", 0.0}, {"landmarks_covered", 0.0}, {"min_dist_sum", 0.0}}));
  state["metrics"]["collisions"] = 4;
  env.env->load_state(state);
  env.env->observe(env.outputs.slot);
  EXPECT_EQ(env.outputs.metrics[0], 4.0);

  nlohmann::json bad_name = state;
  bad_name["metrics"] = {{"colisions", 1}};
  try {
    env.env->load_state(bad_name);
    ADD_FAILURE() << "an unknown metric was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.colisions is not a metric"), std::string::npos) << e.what();
  }
  nlohmann::json bad_value = state;
  bad_value["metrics"] = {{"collisions", "many"}};
  EXPECT_THROW(env.env->load_state(bad_value), InputError);
  EXPECT_EQ(env.env->save_state()["metrics"]["collisions"], 4.0) << "a rejected state leaves the env unchanged";
}

}  // namespace
}  // namespace covey::testing
