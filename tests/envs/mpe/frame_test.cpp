// What covey render draws of an MPE world (MpeEnv::frame()): every entity where the state puts it,
// with the reference's size and its render colour (reset_world's entity.color, which follows the
// hidden goals), and the communication state of the agents that speak.
#include <gtest/gtest.h>

#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

using Rgb = std::vector<double>;

// The frame after reset(seed), and the state it was drawn from.
struct Drawn {
  nlohmann::json frame, state;
};
Drawn drawn(const std::string& env_name, uint64_t seed, const Params& params = {}) {
  SingleEnv env(env_name, params);
  env.reset(seed);
  return {env.env->frame(), env.env->save_state()};
}

Rgb colour(const nlohmann::json& frame, const std::string& name) {
  for (const auto& e : frame["entities"]) {
    if (e["name"] == name) return e["color"].get<Rgb>();
  }
  ADD_FAILURE() << "no entity " << name;
  return {};
}

int landmark_number(const nlohmann::json& name) { return std::stoi(name.get<std::string>().substr(9)); }

void expect_rgb(const Rgb& got, const Rgb& expected, const std::string& what) {
  ASSERT_EQ(got.size(), 3u) << what;
  for (size_t k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(got[k], expected[k]) << what << " channel " << k;
}

TEST(MpeFrame, EntitiesWhereTheStatePutsThemWithTheReferenceSizes) {
  const Drawn d = drawn("mpe/simple_spread", 3);
  const auto& entities = d.frame["entities"];
  ASSERT_EQ(entities.size(), 6u);
  EXPECT_EQ(d.frame["t"], 0);
  EXPECT_EQ(d.frame["continuous_actions"], false);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(entities[i]["name"], d.state["entities"][i]["name"]);
    EXPECT_EQ(entities[i]["p_pos"], d.state["entities"][i]["p_pos"]);
    EXPECT_EQ(entities[i]["agent"], i < 3);
    EXPECT_DOUBLE_EQ(entities[i]["size"].get<double>(), i < 3 ? 0.15 : 0.05);
    EXPECT_FALSE(entities[i].contains("c")) << "simple_spread's agents are silent";
    expect_rgb(entities[i]["color"].get<Rgb>(), i < 3 ? Rgb{0.35, 0.35, 0.85} : Rgb{0.25, 0.25, 0.25}, "spread");
  }
  const Drawn tag = drawn("mpe/simple_tag", 1);
  expect_rgb(colour(tag.frame, "adversary_2"), {0.85, 0.35, 0.35}, "tag adversary");
  expect_rgb(colour(tag.frame, "agent_0"), {0.35, 0.85, 0.35}, "tag agent");
  EXPECT_DOUBLE_EQ(tag.frame["entities"][4]["size"].get<double>(), 0.2);  // landmark_0
}

TEST(MpeFrame, ColoursFollowTheHiddenGoalsAsTheReferenceColoursThem) {
  for (uint64_t seed = 0; seed < 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Drawn adv = drawn("mpe/simple_adversary", seed);
    for (int l = 0; l < 2; ++l) {
      const std::string name = "landmark_" + std::to_string(l);
      expect_rgb(colour(adv.frame, name), adv.state["goal"] == name ? Rgb{0.15, 0.65, 0.15} : Rgb{0.15, 0.15, 0.15},
                 "adversary's " + name);
    }
    expect_rgb(colour(adv.frame, "adversary_0"), {0.85, 0.35, 0.35}, "adversary");

    const Drawn sl = drawn("mpe/simple_speaker_listener", seed);
    const Rgb goal = colour(sl.frame, sl.state["goal"].get<std::string>());
    expect_rgb(colour(sl.frame, "listener_0"), {goal[0] + 0.45, goal[1] + 0.45, goal[2] + 0.45}, "listener");
    expect_rgb(colour(sl.frame, "speaker_0"), {0.25, 0.25, 0.25}, "speaker");
    EXPECT_TRUE(sl.frame["entities"][0].contains("c")) << "the speaker speaks";
    EXPECT_FALSE(sl.frame["entities"][1].contains("c")) << "the listener is silent";

    // Agent i's goal_a is the other agent, coloured as agent i's goal_b.
    const Drawn ref = drawn("mpe/simple_reference", seed);
    const Rgb landmark_colours[3] = {{0.75, 0.25, 0.25}, {0.25, 0.75, 0.25}, {0.25, 0.25, 0.75}};
    expect_rgb(colour(ref.frame, "agent_1"), landmark_colours[landmark_number(ref.state["goals"]["agent_0"])], "agent_1");
    expect_rgb(colour(ref.frame, "agent_0"), landmark_colours[landmark_number(ref.state["goals"]["agent_1"])], "agent_0");

    const Drawn push = drawn("mpe/simple_push", seed);
    Rgb agent = {0.25, 0.25, 0.25};
    agent[static_cast<size_t>(landmark_number(push.state["goal"])) + 1] += 0.5;
    expect_rgb(colour(push.frame, "agent_0"), agent, "push agent");
    expect_rgb(colour(push.frame, "landmark_1"), {0.1, 0.1, 0.9}, "push landmark_1");

    const Drawn crypto = drawn("mpe/simple_crypto", seed);
    const int g = landmark_number(crypto.state["goal"]);
    expect_rgb(colour(crypto.frame, "bob_0"), {g == 0 ? 1.0 : 0.0, g == 1 ? 1.0 : 0.0, 0.0}, "bob");
    expect_rgb(colour(crypto.frame, "eve_0"), {0.75, 0.25, 0.25}, "eve");
  }
  const Drawn comm = drawn("mpe/simple_world_comm", 0);
  expect_rgb(colour(comm.frame, "leadadversary_0"), {0.95 - 0.3, 0.45 - 0.3, 0.45 - 0.3}, "leader");
  expect_rgb(colour(comm.frame, "adversary_0"), {0.95, 0.45, 0.45}, "adversary");
  expect_rgb(colour(comm.frame, "food_0"), {0.15, 0.15, 0.65}, "food");
  expect_rgb(colour(comm.frame, "forest_1"), {0.6, 0.9, 0.6}, "forest");
  EXPECT_TRUE(comm.frame["entities"][0].contains("c")) << "the leader speaks";
}

}  // namespace
}  // namespace covey::testing::mpe
