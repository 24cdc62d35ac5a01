// The runner's part of state.json (covey/rl/training_envs.h): it round-trips, and a damaged one is
// an InputError naming the field that leaves the runner as it was (fuzz/runner_state_fuzz.cpp
// searches the same contract).
#include <cstdint>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/rl/training_envs.h"

namespace covey::rl {
namespace {

struct Runner {
  EnvFactory factory{"mpe/simple_spread", {}};
  TrainingEnvs envs{factory, 2, 1, 7, std::vector<GroupControl>(factory.spec().groups.size())};
  Runner() {
    for (int s = 0; s < 30; ++s) envs.step();  // one episode each ended, the next under way
  }
  nlohmann::json saved() const {
    nlohmann::json out;
    envs.save_json(out);
    return out;
  }
};

// The InputError loading `state` gives (or "no error"), and whether the runner kept its state.
std::string load_error(Runner& r, const nlohmann::json& state, bool* unchanged) {
  const auto before = r.saved();
  std::string message = "no error";
  try {
    r.envs.load_json(state, "runner state");
  } catch (const InputError& e) {
    message = e.what();
  }
  *unchanged = r.saved() == before;
  return message;
}

TEST(TrainingEnvsState, RoundTripsWithPendingEpisodes) {
  Runner a, b;
  const auto state = a.saved();
  ASSERT_EQ(state["pending_episodes"], 2);
  ASSERT_EQ(state["pending_records"].size(), 2u * 5u);  // env-steps, the group's return, 3 metrics
  for (int s = 0; s < 3; ++s) b.envs.step();
  b.envs.load_json(state, "runner state");
  EXPECT_EQ(b.saved(), state);
  a.envs.step();
  b.envs.step();
  EXPECT_EQ(b.saved(), a.saved());  // and steps on as the original does
}

TEST(TrainingEnvsState, DamagedFieldsAreNamedAndChangeNothing) {
  Runner r;
  const auto good = r.saved();
  struct Case {
    const char* field;
    nlohmann::json value;
  };
  const Case cases[] = {
      {"fixed_rng", nlohmann::json::array({0, 0, 0, 0})},
      {"fixed_rng", nlohmann::json::array({1, 2, 3})},
      {"env_steps", -1},
      {"pending_episodes", -1},
      // More episodes than env-steps (their records' size would overflow a multiplication).
      {"pending_episodes", int64_t{1} << 62},
      {"pending_episodes", 61},
      {"pending_records", nlohmann::json::array({1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5})},
      {"pending_records", nlohmann::json::array({1.0, 2.0})},
      {"partial_returns", nlohmann::json::array({0.0})},
  };
  for (const auto& c : cases) {
    auto state = good;
    state[c.field] = c.value;
    bool unchanged = false;
    const auto message = load_error(r, state, &unchanged);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << " = " << c.value.dump() << ": " << message;
    EXPECT_TRUE(unchanged) << c.field;
  }
}

TEST(TrainingEnvsState, FewerRecordsThanEpisodesReadBackAsSaved) {
  // A run resumed from a checkpoint older than episode records counts its pending episodes without
  // listing them, and lists the ones that end after: its saved state must resume too.
  Runner r;
  auto state = r.saved();
  state.erase("pending_records");
  r.envs.load_json(state, "runner state");
  for (int s = 0; s < 25; ++s) r.envs.step();  // two more episodes end, listed
  const auto resumed = r.saved();
  ASSERT_EQ(resumed["pending_episodes"], 4);
  ASSERT_EQ(resumed["pending_records"].size(), 2u * 5u);
  Runner fresh;
  fresh.envs.load_json(resumed, "runner state");
  EXPECT_EQ(fresh.saved(), resumed);
}

TEST(TrainingEnvsState, ABadEnvStateLeavesTheTallyAsItWas) {
  Runner r;
  auto state = r.saved();
  // A valid tally of other values beside an env state that cannot load: nothing is taken.
  state["pending_episodes"] = 0;
  state["pending_records"] = nlohmann::json::array();
  state["env"]["seed"] = "seven";
  bool unchanged = false;
  EXPECT_NE(load_error(r, state, &unchanged), "no error");
  EXPECT_TRUE(unchanged);
}

}  // namespace
}  // namespace covey::rl
