// Conformance: covey's MPE against episodes recorded from PettingZoo 1.25.0 itself
// (tests/data/mpe/*.json; provenance in each file's "generator" field). From the recorded initial
// world state and the recorded actions, every step's observations must match within 1e-6 (float32)
// and rewards within 1e-9, with the same truncation flags; the world state within 1e-9.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "covey/core/json_fields.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

void expect_obs(const SingleEnv& env, const nlohmann::json& expected, const std::string& where) {
  for (const auto& [agent, values] : expected.items()) {
    const auto obs = env.obs(agent);
    ASSERT_EQ(obs.size(), values.size()) << where << " " << agent;
    for (size_t k = 0; k < obs.size(); ++k) {
      EXPECT_NEAR(obs[k], values[k].get<double>(), 1e-6) << where << " " << agent << " obs[" << k << "]";
    }
  }
}

TEST(MpeConformance, RecordedReferenceEpisodesMatchStepByStep) {
  const auto files = recorded_files("mpe");
  ASSERT_FALSE(files.empty());
  int episodes = 0;
  for (const auto& file : files) {
    const nlohmann::json data = read_json_file(file.string());
    for (const auto& episode : data.at("episodes")) {
      const std::string where = episode_label(file, episode);
      SingleEnv env(mpe_env_name(episode.at("env")), reference_params(episode));
      env.env->load_state(reference_start_state(episode));
      env.env->observe(env.outputs.slot);
      expect_obs(env, episode.at("initial_obs"), where + " t=0");
      for (const auto& step : episode.at("steps")) {
        const std::string at = where + " t=" + step.at("t").dump();
        env.step(step.at("actions"));
        expect_obs(env, step.at("obs"), at);
        for (const auto& [agent, reward] : step.at("rewards").items()) {
          EXPECT_NEAR(env.reward(agent), reward.get<double>(), 1e-9) << at << " reward " << agent;
          EXPECT_EQ(env.truncated(agent), step.at("truncations").at(agent).get<bool>()) << at << " " << agent;
          EXPECT_EQ(env.terminated(agent), step.at("terminations").at(agent).get<bool>()) << at << " " << agent;
        }
        const nlohmann::json state = env.env->save_state();
        const auto& expected_entities = step.at("state");
        for (size_t i = 0; i < expected_entities.size(); ++i) {
          for (const char* field : {"p_pos", "p_vel"}) {
            for (int k = 0; k < 2; ++k) {
              EXPECT_NEAR(state["entities"][i][field][k].get<double>(), expected_entities[i][field][k].get<double>(),
                          1e-9)
                  << at << " " << expected_entities[i]["name"] << " " << field;
            }
          }
        }
        if (::testing::Test::HasFailure()) return;  // one divergence cascades; report the first
      }
      ++episodes;
    }
  }
  std::cout << "matched " << episodes << " recorded episodes\n";
}

}  // namespace
}  // namespace covey::testing
