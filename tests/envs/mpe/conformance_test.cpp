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

std::string covey_name(const std::string& reference_env) {
  // "simple_spread_v3" -> "mpe/simple_spread"
  return "mpe/" + reference_env.substr(0, reference_env.rfind("_v"));
}

std::string underscored(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

nlohmann::json start_state(const nlohmann::json& episode) {
  nlohmann::json state;
  state["entities"] = nlohmann::json::array();
  for (auto e : episode.at("initial_state")) {
    e["name"] = underscored(e.at("name").get<std::string>());
    state["entities"].push_back(e);
  }
  for (const char* hidden : {"goal", "goals", "key"}) {
    if (episode.contains(hidden)) state[hidden] = episode[hidden];
  }
  return state;
}

std::map<std::string, std::string> params_of(const nlohmann::json& episode) {
  std::map<std::string, std::string> params;
  for (const auto& [key, value] : episode.at("env_kwargs").items()) {
    params[key] = value.is_boolean() ? (value.get<bool>() ? "true" : "false") : value.dump();
  }
  return params;
}

void expect_obs(const SingleEnv& env, const nlohmann::json& expected, const std::string& where) {
  for (const auto& [agent, values] : expected.items()) {
    const auto obs = env.obs(agent);
    ASSERT_EQ(obs.size(), values.size()) << where << " " << agent;
    for (size_t k = 0; k < obs.size(); ++k) {
      EXPECT_NEAR(obs[k], values[k].get<double>(), 1e-6) << where << " " << agent << " obs[" << k << "]";
    }
  }
}

std::vector<std::filesystem::path> recorded_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(data_path("mpe"))) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(MpeConformance, RecordedReferenceEpisodesMatchStepByStep) {
  const auto files = recorded_files();
  ASSERT_FALSE(files.empty());
  int episodes = 0;
  for (const auto& file : files) {
    const nlohmann::json data = read_json_file(file.string());
    for (const auto& episode : data.at("episodes")) {
      const std::string where = file.filename().string() + " " + episode.at("env").get<std::string>() + " seed " +
                                episode.at("seed").dump() +
                                (episode.at("continuous_actions").get<bool>() ? " continuous" : " discrete");
      SingleEnv env(covey_name(episode.at("env")), params_of(episode));
      env.env->load_state(start_state(episode));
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
