// mpe/simple_crypto: spaces and groups (eve, bob, alice), observation layout (message, key,
// alice's word), rewards with and without answers on hand-built states, the order of reset's
// draws, and the validation of the "goal" and "key" choices.
#include <gtest/gtest.h>

#include <functional>

#include "covey/core/error.h"
#include "covey/envs/mpe/simple_crypto.h"
#include "tests/envs/mpe/mpe_test_support.h"
#include "tests/envs/mpe/scripted_random.h"

namespace covey::testing::mpe {
namespace {

using covey::mpe::SimpleCrypto;
using covey::mpe::World;

const char* kCryptoEnv = "mpe/simple_crypto";

TEST(SimpleCrypto, SpacesAsTheReference) {
  const Space d = Space::discrete(4), b = Space::box(0, 1, {4});
  expect_groups(kCryptoEnv, {{"eve", {"eve_0"}, 4, d, b}, {"bob", {"bob_0"}, 8, d, b}, {"alice", {"alice_0"}, 8, d, b}});
}

nlohmann::json hand_built_crypto(const std::string& goal, const std::string& key) {
  auto eve = entity("eve_0", 0.5, 0.5);
  auto bob = entity("bob_0", -0.5, 0.25);
  auto alice = entity("alice_0", 0.25, -0.75);
  eve["c"] = {0, 0, 0, 1};
  bob["c"] = {0, 1, 0, 0};
  alice["c"] = {0.25, 0.5, 0, 1};
  auto state = state_of({eve, bob, alice, entity("landmark_0", 0.1, 0.2), entity("landmark_1", -0.3, 0.4)}, goal);
  state["key"] = key;
  return state;
}

TEST(SimpleCrypto, ObservationLayout) {
  SingleEnv env(kCryptoEnv, {});
  load(env, hand_built_crypto("landmark_1", "landmark_0"));
  expect_obs(env.obs("alice_0"), {0, 1, 0, 0, 1, 0, 0, 0}, "alice_0: message, key");
  expect_obs(env.obs("bob_0"), {1, 0, 0, 0, 0.25, 0.5, 0, 1}, "bob_0: key, alice's word");
  expect_obs(env.obs("eve_0"), {0.25, 0.5, 0, 1}, "eve_0: alice's word");
  load(env, hand_built_crypto("landmark_0", "landmark_1"));
  expect_obs(env.obs("alice_0"), {1, 0, 0, 0, 0, 1, 0, 0}, "alice_0 with the choices swapped");
  expect_obs(env.obs("bob_0"), {0, 1, 0, 0, 0.25, 0.5, 0, 1}, "bob_0 with the choices swapped");
}

TEST(SimpleCrypto, RewardsDiscrete) {
  SingleEnv env(kCryptoEnv, {});
  load(env, hand_built_crypto("landmark_1", "landmark_0"));
  // eve guesses the message (word 1), bob does not (word 2): |e2 - e1|^2 = 2.
  env.step({{"eve_0", 1}, {"bob_0", 2}, {"alice_0", 0}});
  EXPECT_EQ(env.reward("eve_0"), 0.0);
  EXPECT_EQ(env.reward("bob_0"), -2.0);
  EXPECT_EQ(env.reward("alice_0"), -2.0);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0, 1, 2, 0}));
  expect_obs(env.obs("eve_0"), {1, 0, 0, 0}, "eve_0 hears alice's new word");
  // Now bob decodes and eve does not.
  env.step({{"eve_0", 3}, {"bob_0", 1}, {"alice_0", 2}});
  EXPECT_EQ(env.reward("eve_0"), -2.0);
  EXPECT_EQ(env.reward("bob_0"), 2.0);
  EXPECT_EQ(env.reward("alice_0"), 2.0);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{1, 0, 0, 2}));
  // The agents never move.
  const auto s = env.env->save_state()["entities"];
  EXPECT_EQ(s[1]["p_pos"], (nlohmann::json{-0.5, 0.25}));
  EXPECT_EQ(s[1]["p_vel"], (nlohmann::json{0.0, 0.0}));
}

TEST(SimpleCrypto, RewardsContinuousSkipSilentListeners) {
  SingleEnv env(kCryptoEnv, {{"continuous_actions", "true"}});
  load(env, hand_built_crypto("landmark_1", "landmark_0"));
  // An all-zero word counts as no answer: eve's term is skipped.
  const std::vector<float> quiet(4, 0.0f);
  env.step({{"eve_0", quiet}, {"bob_0", {0.5f, 0.75f, 0.0f, 0.0f}}, {"alice_0", quiet}});
  EXPECT_EQ(env.reward("eve_0"), 0.0);
  // bob: (0.5)^2 + (0.75 - 1)^2 = 0.3125.
  EXPECT_EQ(env.reward("bob_0"), -0.3125);
  EXPECT_EQ(env.reward("alice_0"), -0.3125);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{1, 0, 0.3125, 1}));
  env.step({{"eve_0", {0.25f, 0.5f, 0.0f, 0.25f}}, {"bob_0", quiet}, {"alice_0", quiet}});
  // eve: 0.0625 + 0.25 + 0.0625 = 0.375, added for alice and bob, whose own term is skipped.
  EXPECT_EQ(env.reward("eve_0"), -0.375);
  EXPECT_EQ(env.reward("bob_0"), 0.375);
  EXPECT_EQ(env.reward("alice_0"), 0.375);
  EXPECT_EQ(env.outputs.metrics, (std::vector<double>{0, 1, 1, 0.375}));
}

TEST(SimpleCrypto, ResetDrawsGoalThenKeyThenPositions) {
  SimpleCrypto scenario(resolve_params("test", SimpleCrypto::params(), {}));
  World world;
  scenario.build(world);
  world.finalize();
  ScriptedRandom random({1, 0});
  scenario.reset(world, random);
  EXPECT_EQ(random.log(), "ii" + std::string(10, 'd'));
  nlohmann::json hidden;
  scenario.save_hidden(hidden);
  EXPECT_EQ(hidden["goal"], "landmark_1");
  EXPECT_EQ(hidden["key"], "landmark_0");
  EXPECT_EQ(world.px[2], ScriptedRandom::uniform_of(4, -1, 1)) << "alice_0's position, drawn though unused";
  EXPECT_EQ(world.py[4], ScriptedRandom::uniform_of(9, -1, 1));
}

TEST(SimpleCrypto, BadStatesRejected) { expect_bad_states_rejected(kCryptoEnv, true); }

TEST(SimpleCrypto, BadKeyRejected) {
  SingleEnv env(kCryptoEnv, {});
  env.reset(4);
  const nlohmann::json good = env.env->save_state();
  env.reset(5);
  const nlohmann::json before = env.env->save_state();
  const std::vector<std::function<void(nlohmann::json&)>> corruptions = {
      [](nlohmann::json& s) { s.erase("key"); },
      [](nlohmann::json& s) { s["key"] = "landmark_2"; },
      [](nlohmann::json& s) { s["key"] = "alice_0"; },
      [](nlohmann::json& s) { s["key"] = nlohmann::json::array({1, 0, 0, 0}); },
  };
  for (const auto& corrupt : corruptions) {
    nlohmann::json bad = good;
    corrupt(bad);
    try {
      env.env->load_state(bad);
      ADD_FAILURE() << "accepted a bad key: " << bad.dump();
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("key"), std::string::npos) << message;
      EXPECT_NE(message.find("landmark_0 landmark_1"), std::string::npos) << message;
    }
    EXPECT_EQ(env.env->save_state(), before);
  }
}

}  // namespace
}  // namespace covey::testing::mpe
