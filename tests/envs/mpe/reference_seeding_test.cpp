// reference_seeding=true: reset(seed) must give the very start PettingZoo 1.25 gave for that seed
// in every recorded episode (tests/data/mpe/*.json): every entity's position, velocity and
// communication bit for bit, the reset observations exactly, and the scenario's hidden choices
// (goal, goals, key). A start that is merely close means a draw was taken in the wrong order or by
// the wrong method, so nothing here is compared with a tolerance.
#include <gtest/gtest.h>

#include <exception>
#include <iostream>
#include <string>

#include "covey/core/json_fields.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

// Names inside a hidden choice written the reference's way ("landmark 1") or covey's.
nlohmann::json underscored_names(const nlohmann::json& value) {
  if (value.is_string()) return underscored(value.get<std::string>());
  if (!value.is_object()) return value;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, item] : value.items()) out[underscored(key)] = underscored_names(item);
  return out;
}

void expect_start(SingleEnv& env, const nlohmann::json& episode, const std::string& where) {
  const nlohmann::json state = env.env->save_state();
  const auto& expected = episode.at("initial_state");
  ASSERT_EQ(state.at("entities").size(), expected.size()) << where;
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto& want = expected[i];
    const auto& got = state["entities"][i];
    const std::string name = underscored(want.at("name").get<std::string>());
    EXPECT_EQ(got.at("name").get<std::string>(), name) << where;
    for (const char* field : {"p_pos", "p_vel", "c"}) {
      if (!want.contains(field)) continue;
      ASSERT_TRUE(got.contains(field)) << where << " " << name << " has no " << field;
      ASSERT_EQ(got[field].size(), want[field].size()) << where << " " << name << " " << field;
      for (size_t k = 0; k < want[field].size(); ++k) {
        EXPECT_EQ(got[field][k].get<double>(), want[field][k].get<double>())
            << where << " " << name << " " << field << "[" << k << "]";
      }
    }
  }
  for (const char* hidden : {"goal", "goals", "key"}) {
    if (!episode.contains(hidden)) continue;
    ASSERT_TRUE(state.contains(hidden)) << where << ": save_state() has no " << hidden;
    EXPECT_EQ(underscored_names(state[hidden]), underscored_names(episode[hidden])) << where << " " << hidden;
  }
  for (const auto& [agent, values] : episode.at("initial_obs").items()) {
    const auto obs = env.obs(agent);
    ASSERT_EQ(obs.size(), values.size()) << where << " " << agent;
    for (size_t k = 0; k < obs.size(); ++k) {
      // Recorded float32 values widened exactly to float64, so equality is exact.
      EXPECT_EQ(static_cast<double>(obs[k]), values[k].get<double>()) << where << " " << agent << " obs[" << k << "]";
    }
  }
}

TEST(MpeReferenceSeeding, ResetGivesTheRecordedReferenceStart) {
  const auto files = recorded_files("mpe");
  ASSERT_FALSE(files.empty());
  int episodes = 0;
  for (const auto& file : files) {
    const nlohmann::json data = read_json_file(file.string());
    for (const auto& episode : data.at("episodes")) {
      const std::string where = episode_label(file, episode);
      auto params = reference_params(episode);
      params["reference_seeding"] = "true";
      try {
        SingleEnv env(mpe_env_name(episode.at("env")), params);
        env.reset(episode.at("seed").get<uint64_t>());
        expect_start(env, episode, where);
      } catch (const std::exception& e) {
        ADD_FAILURE() << where << ": " << e.what();
        continue;
      }
      ++episodes;
    }
  }
  std::cout << "reproduced the start of " << episodes << " recorded episodes\n";
}

TEST(MpeReferenceSeeding, IsOffByDefaultAndChangesTheStart) {
  // covey's own generator stays the default; the two must differ, or the flag would do nothing.
  SingleEnv fast("mpe/simple_spread", {});
  SingleEnv reference("mpe/simple_spread", {{"reference_seeding", "true"}});
  fast.reset(0);
  reference.reset(0);
  EXPECT_NE(fast.env->save_state()["entities"], reference.env->save_state()["entities"]);
}

TEST(MpeReferenceSeeding, EveryScenarioStartsElsewhereForAnotherSeedUnderEitherGenerator) {
  for (const EnvEntry& entry : env_registry()) {
    if (entry.name.rfind("mpe/", 0) != 0) continue;
    for (const char* reference : {"false", "true"}) {
      SingleEnv a(entry.name, {{"reference_seeding", reference}}), b(entry.name, {{"reference_seeding", reference}});
      a.reset(7);
      b.reset(8);
      EXPECT_NE(a.env->save_state()["entities"], b.env->save_state()["entities"])
          << entry.name << " reference_seeding=" << reference;
    }
  }
}

}  // namespace
}  // namespace covey::testing
