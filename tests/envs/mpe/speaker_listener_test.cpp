// mpe/simple_speaker_listener: spaces, observation layout (the goal's colour, the speaker's
// word) and the squared-distance reward on hand-built states, and the goal's validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

const char* kSpeakerListenerEnv = "mpe/simple_speaker_listener";

TEST(SimpleSpeakerListener, SpacesAsTheReference) {
  // The speaker cannot move: one word of 3 (Discrete) or c alone (Box).
  expect_groups(kSpeakerListenerEnv, {{"speaker", {"speaker_0"}, 3, Space::discrete(3), Space::box(0, 1, {3})},
                       {"listener", {"listener_0"}, 11, Space::discrete(5), Space::box(0, 1, {5})}});
}

nlohmann::json hand_built_speaker_listener(const std::string& goal) {
  auto speaker = entity("speaker_0", -0.5, 0.75);
  speaker["c"] = {0.5, 0.25, 0.0};
  auto listener = entity("listener_0", 0.25, 0.5, 0.125, -0.25);
  listener["c"] = {0.0, 0.0, 0.0};
  return state_of({speaker, listener, entity("landmark_0", -1, 0), entity("landmark_1", 0, -1),
                   entity("landmark_2", 0.5, 0)},
                  goal);
}

TEST(SimpleSpeakerListener, ObservationLayout) {
  SingleEnv env(kSpeakerListenerEnv, {});
  const std::vector<std::vector<double>> colours = {{0.65, 0.15, 0.15}, {0.15, 0.65, 0.15}, {0.15, 0.15, 0.65}};
  for (int k = 0; k < 3; ++k) {
    load(env, hand_built_speaker_listener("landmark_" + std::to_string(k)));
    expect_obs(env.obs("speaker_0"), colours[k], "speaker_0 with goal landmark_" + std::to_string(k));
  }
  // p_vel, landmarks relative, the speaker's c.
  expect_obs(env.obs("listener_0"), {0.125, -0.25, -1.25, -0.5, -0.25, -1.5, 0.25, -0.5, 0.5, 0.25, 0},
             "listener_0");
}

TEST(SimpleSpeakerListener, RewardIsMinusSquaredDistance) {
  SingleEnv env(kSpeakerListenerEnv, {});
  auto state = hand_built_speaker_listener("landmark_2");
  state["entities"][1]["p_vel"] = {0.0, 0.0};
  load(env, state);
  env.step({{"speaker_0", 1}, {"listener_0", 0}});
  // listener (0.25, 0.5), goal (0.5, 0): -(0.25^2 + 0.5^2) for both agents.
  EXPECT_EQ(env.reward("speaker_0"), -0.3125);
  EXPECT_EQ(env.reward("listener_0"), -0.3125);
  // The word is one-hot in the speaker's c, which the listener hears after the step.
  const auto obs = env.obs("listener_0");
  expect_obs({obs.begin() + 8, obs.end()}, {0, 1, 0}, "listener_0 hears word 1");
  EXPECT_EQ(env.outputs.metrics[0], std::sqrt(0.3125));
  EXPECT_EQ(env.outputs.metrics[1], 0.0);

  state["entities"][1]["p_pos"] = {0.5, 0.0625};
  load(env, state);
  step_all(env);
  EXPECT_EQ(env.reward("listener_0"), -0.0625 * 0.0625);
  EXPECT_EQ(env.outputs.metrics[1], 1.0) << "0.0625 from the goal is a success";
}

TEST(SimpleSpeakerListener, ContinuousWordIsTakenRaw) {
  SingleEnv env(kSpeakerListenerEnv, {{"continuous_actions", "true"}});
  auto state = hand_built_speaker_listener("landmark_0");
  state["entities"][1]["p_vel"] = {0.0, 0.0};
  load(env, state);
  env.step({{"speaker_0", {0.25, 0.5, 0.75}}, {"listener_0", {0.0, 0.0, 1.0, 0.0, 0.0}}});
  const auto obs = env.obs("listener_0");
  // Full right throttle: u = 5, so after one step p_vel = 0.5 and the position is unchanged.
  expect_obs({obs.begin(), obs.begin() + 2}, {0.5, 0}, "listener_0 p_vel");
  expect_obs({obs.begin() + 8, obs.end()}, {0.25, 0.5, 0.75}, "listener_0 hears c");
  expect_obs(env.obs("speaker_0"), {0.65, 0.15, 0.15}, "speaker_0");
}

TEST(SimpleSpeakerListener, BadStatesRejected) { expect_bad_states_rejected(kSpeakerListenerEnv, true); }

}  // namespace
}  // namespace covey::testing::mpe
