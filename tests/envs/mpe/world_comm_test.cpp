// mpe/simple_world_comm: spaces and groups (leader, adversaries, good agents), the forest
// visibility rules and observation layouts on a hand-built state, rewards (tags, boundary, food),
// the leader's word, the order of reset's draws, and the entity names a state must give.
#include <gtest/gtest.h>

#include <cmath>

#include "covey/envs/mpe/simple_world_comm.h"
#include "tests/envs/mpe/mpe_test_support.h"
#include "tests/envs/mpe/scripted_random.h"

namespace covey::testing::mpe {
namespace {

using covey::mpe::SimpleWorldComm;
using covey::mpe::World;

const char* kWorldCommEnv = "mpe/simple_world_comm";

TEST(SimpleWorldComm, SpacesAsTheReference) {
  const Space d = Space::discrete(5), b = Space::box(0, 1, {5});
  expect_groups(kWorldCommEnv, {{"leadadversary", {"leadadversary_0"}, 34, Space::discrete(20), Space::box(0, 1, {9})},
                       {"adversary", {"adversary_0", "adversary_1", "adversary_2"}, 34, d, b},
                       {"agent", {"agent_0", "agent_1"}, 28, d, b}});
  // 3 good, 2 adversaries, 2 obstacles, 1 food, 1 forest: 4 landmarks, 5 agents.
  SingleEnv other(kWorldCommEnv, {{"num_good", "3"}, {"num_adversaries", "2"}, {"num_obstacles", "2"}, {"num_food", "1"},
                         {"num_forests", "1"}});
  const EnvSpec& spec = other.env->spec();
  EXPECT_EQ(spec.groups[1].agents, (std::vector<std::string>{"adversary_0"}));
  EXPECT_EQ(spec.groups[0].obs_size(), 4 + 8 + 8 + 6 + 1 + 4);
  EXPECT_EQ(spec.groups[2].obs_size(), 4 + 8 + 8 + 1 + 4);
  EXPECT_EQ(other.env->save_state()["entities"][8]["name"], "forest_0");
}

// Forests at (-0.5, -0.5) and (0.5, 0.5), size 0.3. In forest_0: adversary_0 and agent_0; in
// forest_1: adversary_1; in none: the leader, adversary_2 and agent_1.
nlohmann::json forest_state() {
  auto leader = entity("leadadversary_0", 0, -0.5);
  leader["c"] = {0, 1, 0, 0};
  return state_of({leader, entity("adversary_0", -0.5, -0.375, 0.125, 0.25), entity("adversary_1", 0.5, 0.25),
                   entity("adversary_2", 0, 0), entity("agent_0", -0.375, -0.5, 0.25, -0.125),
                   entity("agent_1", 0.25, -0.25, -0.5, 0.375), entity("landmark_0", 0, 0.75),
                   entity("food_0", 0.75, -0.75), entity("food_1", -0.75, 0.75), entity("forest_0", -0.5, -0.5),
                   entity("forest_1", 0.5, 0.5)});
}

TEST(SimpleWorldComm, ForestsHideAgentsExceptFromTheLeader) {
  SingleEnv env(kWorldCommEnv, {});
  load(env, forest_state());
  // Adversaries: p_vel, p_pos, landmarks, others (leader, adversaries, good), good velocities,
  // in_forest, the leader's word. adversary_0 (forest_0) sees only agent_0, who shares it.
  expect_obs(env.obs("adversary_0"),
             {0.125, 0.25, -0.5, -0.375,                                   // own
              0.5, 1.125, 1.25, -0.375, -0.25, 1.125, 0, -0.125, 1, 0.875,  // landmarks
              0, 0, 0, 0, 0, 0, 0.125, -0.125, 0, 0,                        // others
              0.25, -0.125, 0, 0,                                           // good velocities
              1, -1, 0, 1, 0, 0},
             "adversary_0");
  // The leader sees everyone.
  expect_obs(env.obs("leadadversary_0"),
             {0, 0, 0, -0.5,
              0, 1.25, 0.75, -0.25, -0.75, 1.25, -0.5, 0, 0.5, 1,
              -0.5, 0.125, 0.5, 0.75, 0, 0.5, -0.375, 0, 0.25, 0.25,
              0.25, -0.125, -0.5, 0.375,
              -1, -1, 0, 1, 0, 0},
             "leadadversary_0");
  // Outside every forest, adversary_2 sees those outside too: the leader and agent_1.
  const auto adv2 = env.obs("adversary_2");
  expect_obs({adv2.begin() + 14, adv2.begin() + 28}, {0, -0.5, 0, 0, 0, 0, 0, 0, 0.25, -0.25, 0, 0, -0.5, 0.375},
             "adversary_2's others and good velocities");
  // Good agents: p_vel, p_pos, landmarks, others, in_forest, other good agents' velocities.
  expect_obs(env.obs("agent_1"),
             {-0.5, 0.375, 0.25, -0.25,
              -0.25, 1, 0.5, -0.5, -1, 1, -0.75, -0.25, 0.25, 0.75,
              -0.25, -0.25, 0, 0, 0, 0, -0.25, 0.25, 0, 0,
              -1, -1,
              0, 0},
             "agent_1");
  expect_obs(env.obs("agent_0"),
             {0.25, -0.125, -0.375, -0.5,
              0.375, 1.25, 1.125, -0.25, -0.375, 1.25, -0.125, 0, 0.875, 1,
              0, 0, -0.125, 0.125, 0, 0, 0, 0, 0, 0,
              1, -1,
              0, 0},
             "agent_0");
}

// Zero velocities, so positions stay for one step. adversary_0 touches agent_0, who stands on
// food_0; adversary_2 touches agent_1, who is out of bounds in x (1.25).
nlohmann::json reward_state() {
  return state_of({entity("leadadversary_0", -0.5, 0), entity("adversary_0", 0.5, 0.5625),
                   entity("adversary_1", 0, -0.5), entity("adversary_2", 1.25, 0.0625), entity("agent_0", 0.5, 0.5),
                   entity("agent_1", 1.25, 0), entity("landmark_0", 0, -0.9), entity("food_0", 0.5, 0.5),
                   entity("food_1", -0.5, -0.5), entity("forest_0", -0.75, -0.75), entity("forest_1", 0.75, -0.75)});
}

TEST(SimpleWorldComm, Rewards) {
  SingleEnv env(kWorldCommEnv, {});
  load(env, reward_state());
  step_all(env);
  // Good: -5 per touching adversary, -2 * boundary penalty per axis, +2 per food touched, -0.05 *
  // the nearest food's distance.
  EXPECT_EQ(env.reward("agent_0"), -5.0 + 2.0);
  double agent_1 = -5;
  agent_1 -= 2 * std::exp(2 * 1.25 - 2);
  agent_1 -= 0.05 * std::sqrt(0.75 * 0.75 + 0.5 * 0.5);
  EXPECT_EQ(env.reward("agent_1"), agent_1);
  // Adversaries: -0.1 * the nearest good agent's distance, then +5 for each of the 2 tags.
  auto adversary = [](double nearest) {
    double r = -0.1 * nearest;
    r += 5;
    r += 5;
    return r;
  };
  EXPECT_EQ(env.reward("leadadversary_0"), adversary(std::sqrt(1.25)));
  EXPECT_EQ(env.reward("adversary_0"), adversary(0.0625));
  EXPECT_EQ(env.reward("adversary_1"), adversary(std::sqrt(1.25)));
  EXPECT_EQ(env.reward("adversary_2"), adversary(0.0625));
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{2, 1}));
  // The contacts pushed them apart: touch again, carrying the episode's metrics in the state.
  nlohmann::json again = reward_state();
  again["metrics"] = env.env->save_state()["metrics"];
  load(env, again);
  step_all(env);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{4, 2})) << "metrics add up over steps";
}

TEST(SimpleWorldComm, OnlyTheLeaderSpeaksToTheAdversaries) {
  SingleEnv env(kWorldCommEnv, {});
  load(env, forest_state());
  // The leader's Discrete(20): move = a % 5 (4: up), word = a / 5.
  env.step({{"leadadversary_0", 5 * 2 + 4}, {"adversary_0", 0}, {"adversary_1", 0}, {"adversary_2", 0},
            {"agent_0", 0}, {"agent_1", 0}});
  for (const char* agent : {"leadadversary_0", "adversary_0", "adversary_1", "adversary_2"}) {
    const auto obs = env.obs(agent);
    expect_obs({obs.end() - 4, obs.end()}, {0, 0, 1, 0}, agent);
  }
  const auto s = env.env->save_state()["entities"];
  EXPECT_EQ(s[0]["p_vel"][1].get<double>(), 3.0 * 0.1) << "the leader's accel is 3";
  EXPECT_EQ(s[1]["c"], (nlohmann::json{0.0, 0.0, 0.0, 0.0})) << "other adversaries are silent";
}

TEST(SimpleWorldComm, ResetDrawsLandmarksThenFoodAndForestsAgain) {
  SimpleWorldComm scenario(resolve_params("test", SimpleWorldComm::params(), {}));
  World world;
  scenario.build(world);
  world.finalize();
  ScriptedRandom random;
  scenario.reset(world, random);
  // 6 agents (12 draws), 5 landmarks (10), then 2 food (4) and 2 forests (4) again.
  EXPECT_EQ(random.log(), std::string(30, 'd'));
  EXPECT_EQ(world.px[5], ScriptedRandom::uniform_of(10, -1, 1)) << "agent_1";
  EXPECT_EQ(world.px[6], ScriptedRandom::uniform_of(12, -0.9, 0.9)) << "the obstacle keeps its first draw";
  EXPECT_EQ(world.py[7], ScriptedRandom::uniform_of(23, -0.9, 0.9)) << "food_0 is drawn again";
  EXPECT_EQ(world.px[9], ScriptedRandom::uniform_of(26, -0.9, 0.9)) << "forest_0 is drawn again";
  EXPECT_EQ(world.py[10], ScriptedRandom::uniform_of(29, -0.9, 0.9)) << "forest_1";
}

TEST(SimpleWorldComm, BadStatesRejected) { expect_bad_states_rejected(kWorldCommEnv, false); }

}  // namespace
}  // namespace covey::testing::mpe
