// mpe/simple_reference: spaces, observation layout (goal colour, the other agent's word) and the
// local/global reward mix on hand-built states, the order of reset's draws, and the validation
// of the "goals" choice.
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "covey/core/error.h"
#include "covey/envs/mpe/simple_reference.h"
#include "tests/envs/mpe/mpe_test_support.h"
#include "tests/envs/mpe/scripted_random.h"

namespace covey::testing::mpe {
namespace {

using covey::mpe::SimpleReference;
using covey::mpe::World;

const char* kReferenceEnv = "mpe/simple_reference";

std::vector<double> one_hot(int hot, int size) {
  std::vector<double> v(size, 0.0);
  v[hot] = 1.0;
  return v;
}

std::vector<double> concat(std::vector<std::vector<double>> parts) {
  std::vector<double> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(SimpleReference, SpacesAsTheReference) {
  expect_groups(kReferenceEnv, {{"agent", {"agent_0", "agent_1"}, 21, Space::discrete(50), Space::box(0, 1, {15})}});
}

// Landmarks L0 (0.5, 0.5), L1 (-0.75, -0.25), L2 (0, 1). agent_0 sees L2's colour, so agent_1
// must reach L2 (1.25 away); agent_1 sees L0's, which agent_0 must reach (0.625 away).
nlohmann::json hand_built_reference(bool moving) {
  auto a0 = entity("agent_0", 0.125, 0, moving ? 0.5 : 0, moving ? -0.25 : 0);
  auto a1 = entity("agent_1", -0.75, 0, 0, moving ? 0.125 : 0);
  a0["c"] = one_hot(2, 10);
  a1["c"] = one_hot(7, 10);
  auto state = state_of({a0, a1, entity("landmark_0", 0.5, 0.5), entity("landmark_1", -0.75, -0.25),
                         entity("landmark_2", 0, 1)});
  state["goals"] = {{"agent_0", "landmark_2"}, {"agent_1", "landmark_0"}};
  return state;
}

TEST(SimpleReference, ObservationLayout) {
  SingleEnv env(kReferenceEnv, {});
  load(env, hand_built_reference(true));
  // p_vel, landmarks relative, goal_b's colour, the other agent's c.
  expect_obs(env.obs("agent_0"),
             concat({{0.5, -0.25, 0.375, 0.5, -0.875, -0.25, -0.125, 1}, {0.25, 0.25, 0.75}, one_hot(7, 10)}),
             "agent_0");
  expect_obs(env.obs("agent_1"),
             concat({{0, 0.125, 1.25, 0.5, 0, -0.25, 0.75, 1}, {0.75, 0.25, 0.25}, one_hot(2, 10)}), "agent_1");
  auto state = hand_built_reference(true);
  state["goals"]["agent_0"] = "landmark_1";
  load(env, state);
  const auto obs = env.obs("agent_0");
  expect_obs({obs.begin() + 8, obs.begin() + 11}, {0.25, 0.75, 0.25}, "agent_0 seeing landmark_1");
}

TEST(SimpleReference, RewardMixesOwnAndMeanDistance) {
  SingleEnv env(kReferenceEnv, {});
  load(env, hand_built_reference(false));
  step_all(env);  // no move; positions stay
  // local: agent_0 -1.25, agent_1 -0.625; global (mean) -0.9375; reward 0.5 g + 0.5 l.
  EXPECT_EQ(env.reward("agent_0"), -0.9375 * 0.5 + -1.25 * 0.5);
  EXPECT_EQ(env.reward("agent_1"), -0.9375 * 0.5 + -0.625 * 0.5);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0.9375, 0}));

  SingleEnv local(kReferenceEnv, {{"local_ratio", "0.2"}});
  load(local, hand_built_reference(false));
  step_all(local);
  EXPECT_EQ(local.reward("agent_0"), -0.9375 * (1 - 0.2) + -1.25 * 0.2);
  EXPECT_EQ(local.reward("agent_1"), -0.9375 * (1 - 0.2) + -0.625 * 0.2);

  // agent_1 onto L2: agent_0's goal is reached.
  auto state = hand_built_reference(false);
  state["entities"][1]["p_pos"] = {0.0, 1.0};
  load(env, state);
  step_all(env);
  EXPECT_EQ(env.reward("agent_0"), -0.3125 * 0.5 + 0 * 0.5);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0.3125, 1}));
}

TEST(SimpleReference, ActionsMoveAndSpeak) {
  SingleEnv env(kReferenceEnv, {});
  load(env, hand_built_reference(false));
  // Discrete: move = a % 5 (2: right), word = a / 5.
  env.step({{"agent_0", 5 * 3 + 2}, {"agent_1", 5 * 9 + 0}});
  const auto s = env.env->save_state()["entities"];
  EXPECT_EQ(s[0]["p_vel"][0].get<double>(), 0.5) << "accel 5 * dt 0.1";
  EXPECT_EQ(s[0]["p_pos"][0].get<double>(), 0.125) << "position moves with the old velocity";
  auto obs = env.obs("agent_1");
  expect_obs({obs.begin() + 11, obs.end()}, one_hot(3, 10), "agent_1 hears word 3");
  obs = env.obs("agent_0");
  expect_obs({obs.begin() + 11, obs.end()}, one_hot(9, 10), "agent_0 hears word 9");

  SingleEnv box(kReferenceEnv, {{"continuous_actions", "true"}});
  load(box, hand_built_reference(false));
  std::vector<float> a0(15, 0.0f), a1(15, 0.0f);
  a0[5] = 0.25f;
  a0[14] = 0.75f;
  box.step({{"agent_0", a0}, {"agent_1", a1}});
  obs = box.obs("agent_1");
  std::vector<double> heard(10, 0.0);
  heard[0] = 0.25;
  heard[9] = 0.75;
  expect_obs({obs.begin() + 11, obs.end()}, heard, "agent_1 hears agent_0's raw word");
}

TEST(SimpleReference, ResetDrawsGoalsThenPositions) {
  const ParamValues params = resolve_params("test", SimpleReference::params(), {});
  SimpleReference scenario(params);
  World world;
  scenario.build(world);
  world.finalize();
  ScriptedRandom random({2, 0});
  scenario.reset(world, random);
  EXPECT_EQ(random.log(), "ii" + std::string(10, 'd'));
  nlohmann::json hidden;
  scenario.save_hidden(hidden);
  EXPECT_EQ(hidden["goals"], (nlohmann::json{{"agent_0", "landmark_2"}, {"agent_1", "landmark_0"}}));
  EXPECT_EQ(world.px[1], ScriptedRandom::uniform_of(2, -1, 1));
  EXPECT_EQ(world.py[4], ScriptedRandom::uniform_of(9, -1, 1));

  // Over seeds every landmark becomes a goal.
  SingleEnv env(kReferenceEnv, {});
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    env.reset(seed);
    seen.insert(env.env->save_state()["goals"]["agent_1"].get<std::string>());
  }
  EXPECT_EQ(seen, (std::set<std::string>{"landmark_0", "landmark_1", "landmark_2"}));
}

TEST(SimpleReference, BadStatesRejected) { expect_bad_states_rejected(kReferenceEnv, false); }

TEST(SimpleReference, BadGoalsRejected) {
  SingleEnv env(kReferenceEnv, {});
  env.reset(4);
  const nlohmann::json good = env.env->save_state();
  env.reset(5);
  const nlohmann::json before = env.env->save_state();
  struct Case {
    std::string field, valid;  // the message names the field and lists a valid value
    std::function<void(nlohmann::json&)> corrupt;
  };
  const std::vector<Case> cases = {
      {"goals", "landmark_0", [](nlohmann::json& s) { s.erase("goals"); }},
      {"goals", "landmark_0", [](nlohmann::json& s) { s["goals"] = "landmark_1"; }},
      {"goals.agent_1", "landmark_0", [](nlohmann::json& s) { s["goals"].erase("agent_1"); }},
      {"goals.agent_0", "landmark_2", [](nlohmann::json& s) { s["goals"]["agent_0"] = "landmark_3"; }},
      {"goals.agent_0", "landmark_2", [](nlohmann::json& s) { s["goals"]["agent_0"] = "agent_1"; }},
      {"goals.agent_1", "landmark_1", [](nlohmann::json& s) { s["goals"]["agent_1"] = 2; }},
      {"goals.agent_2", "agent_1", [](nlohmann::json& s) { s["goals"]["agent_2"] = "landmark_0"; }},
  };
  for (const auto& c : cases) {
    nlohmann::json bad = good;
    c.corrupt(bad);
    try {
      env.env->load_state(bad);
      ADD_FAILURE() << "accepted bad " << c.field << ": " << bad.dump();
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.field), std::string::npos) << message;
      EXPECT_NE(message.find(c.valid), std::string::npos) << message;
    }
    EXPECT_EQ(env.env->save_state(), before) << c.field;
  }
}

}  // namespace
}  // namespace covey::testing::mpe
