// Agents that end while their episode goes on (covey/env/vector_env.h, "agents that end"), on
// toy/arrivals: an ended agent is shown once more and acts no more, a new agent in its slot acts
// from the step after it appears, the episode's auto-reset makes every new agent act, and who acts
// survives a saved and loaded state.
#include <gtest/gtest.h>

#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"

namespace covey {
namespace {

struct ArrivalsBatch {
  ArrivalsBatch() : factory("toy/arrivals", {{"slots", "2"}, {"steps", "8"}, {"lifespan", "3"}}), env(factory, 1, 5) {}
  void step(int32_t a0, int32_t a1) {
    env.discrete_actions(0)[0] = a0;
    env.discrete_actions(0)[1] = a1;
    env.step();
  }
  std::vector<uint8_t> acting() const { return env.group(0).acting; }
  std::vector<uint8_t> active() const { return env.group(0).active; }
  EnvFactory factory;
  VectorEnv env;
};

constexpr int32_t kNameCue0 = 0, kLeave = 2;
using Flags = std::vector<uint8_t>;

TEST(ArrivalsVectorEnv, AnEndedAgentIsShownOnceAndANewOneInItsSlotActsFromTheStepAfter) {
  ArrivalsBatch b;
  EXPECT_EQ(b.acting(), (Flags{1, 1}));
  b.step(kNameCue0, kNameCue0);  // ages 1 and 2
  EXPECT_EQ(b.acting(), (Flags{1, 1}));
  b.step(kLeave, kNameCue0);  // agent 0 leaves; agent 1 reaches its lifespan
  const auto& g = b.env.group(0);
  EXPECT_EQ(g.terminated, (Flags{1, 0}));
  EXPECT_EQ(g.truncated, (Flags{0, 1}));
  EXPECT_EQ(b.active(), (Flags{1, 1})) << "shown once more, with the final observation";
  EXPECT_EQ(b.env.episode_ended()[0], 0);
  EXPECT_EQ(b.acting(), (Flags{0, 0})) << "an ended agent acts no more";
  EXPECT_FLOAT_EQ(g.obs[3 + 2], 1.0f) << "agent 1's final observation: age 3 of 3";

  b.step(kLeave, kLeave);  // ignored: the slots are taken by new agents at this step
  EXPECT_EQ(g.terminated, (Flags{0, 0}));
  EXPECT_EQ(g.truncated, (Flags{0, 0}));
  EXPECT_EQ(g.reward, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(b.active(), (Flags{1, 1}));
  EXPECT_FLOAT_EQ(g.obs[2], 0.0f) << "a new agent, age 0";
  EXPECT_EQ(b.acting(), (Flags{1, 1})) << "the new agents act from the next step";
  EXPECT_EQ(b.env.metrics()[0], 4.0) << "four distinct agents so far";
}

TEST(ArrivalsVectorEnv, TheEpisodesEndTruncatesEveryoneAndItsResetMakesEveryNewAgentAct) {
  ArrivalsBatch b;
  for (int t = 0; t < 7; ++t) b.step(kNameCue0, kNameCue0);
  b.step(kNameCue0, kNameCue0);  // the 8th and last step
  const auto& g = b.env.group(0);
  EXPECT_EQ(b.env.episode_ended()[0], 1);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(g.truncated[i] || !g.final_active[i]) << "slot " << i;
  }
  EXPECT_EQ(b.acting(), (Flags{1, 1}));
  EXPECT_EQ(b.env.metrics()[0], 2.0) << "the new episode's two agents";
}

TEST(ArrivalsVectorEnv, WhoActsSurvivesASavedStateAndAnOldStateTakesTheActiveOnes) {
  ArrivalsBatch b;
  b.step(kNameCue0, kNameCue0);
  b.step(kLeave, kNameCue0);
  const auto saved = b.env.save_state();
  ArrivalsBatch c;
  c.env.load_state(saved);
  EXPECT_EQ(c.acting(), (Flags{0, 0}));
  EXPECT_EQ(c.active(), (Flags{1, 1}));

  auto old = saved;
  old.erase("acting");
  ArrivalsBatch d;
  d.env.load_state(old);
  EXPECT_EQ(d.acting(), (Flags{1, 1}));

  auto bad = saved;
  bad["acting"][0][1] = 2;
  ArrivalsBatch e;
  e.step(kNameCue0, kNameCue0);
  const auto before = e.env.save_state();
  try {
    e.env.load_state(bad);
    FAIL() << "an acting entry of 2 was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("acting[0][1]"), std::string::npos) << error.what();
  }
  EXPECT_EQ(e.env.save_state(), before) << "a rejected state changes nothing";
}

}  // namespace
}  // namespace covey
