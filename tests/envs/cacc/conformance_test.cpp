// Conformance: covey's CACC against episodes recorded from deeprl_network's own env
// (tests/data/cacc/deeprl_network_cacc_catchup_slowdown.json; provenance in its "meta"): catch-up
// and slow-down, 8 and 4 vehicles, random actions, every episode colliding or running to t = 600.
// From the recorded start and actions, every step's observations, both reward variants, the
// global reward, collision and done flags and the platoon's state must equal the reference within
// 1e-9 (relative above 1); reference_seeding must give the recorded start for the recorded seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "covey/core/json_fields.h"
#include "covey/env/registry.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

::testing::AssertionResult close(double got, double want) {
  if (std::fabs(got - want) <= 1e-9 * std::max(1.0, std::fabs(want))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << ", reference " << want;
}

const nlohmann::json& recorded() {
  static const nlohmann::json data = read_json_file(data_path("cacc/deeprl_network_cacc_catchup_slowdown.json"));
  return data;
}

std::string label(const nlohmann::json& e) {
  return e.at("scenario").get<std::string>() + " n=" + e.at("n_vehicle").dump() + " seed " + e.at("seed").dump();
}

std::map<std::string, std::string> params(const nlohmann::json& e, bool train) {
  return {{"n_vehicle", e.at("n_vehicle").dump()}, {"train_reward", train ? "true" : "false"}};
}

nlohmann::json start_state(const nlohmann::json& e) {
  nlohmann::json state = e.at("initial_state");
  state["leader_velocity_mps"] = e.at("leader_velocity_mps");
  return state;
}

// Runs one recorded episode through an env with train_reward = `train`, checking every step.
void replay_episode(const nlohmann::json& e, bool train) {
  const std::string where = label(e) + (train ? " train_reward" : "");
  const EnvFactory factory("cacc/" + e.at("scenario").get<std::string>(), params(e, train));
  const auto env = factory.make();
  env->load_state(start_state(e));
  EnvOutputs out(factory.spec());
  EnvActions actions(factory.spec());
  const int n = e.at("n_vehicle").get<int>();
  std::vector<double> obs(n * 5);
  ASSERT_TRUE(env->observe_f64(0, obs.data()));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(close(obs[i * 5 + k], e["initial_obs"][i][k].get<double>())) << where << " t=0";
  }
  const nlohmann::json& steps = e.at("steps");
  const size_t length = steps.at("obs").size();
  double eval_return = 0;
  for (size_t s = 0; s < length; ++s) {
    const std::string at = where + " t=" + std::to_string(s + 1);
    for (int i = 0; i < n; ++i) actions.discrete[0][i] = e["actions"][s][i].get<int32_t>();
    ASSERT_EQ(out.episode_end, 0) << at;
    env->step(actions.slot, out.slot);
    env->observe_f64(0, obs.data());
    const nlohmann::json state = env->save_state();
    double global = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 5; ++k) {
        ASSERT_TRUE(close(obs[i * 5 + k], steps["obs"][s][i][k].get<double>())) << at << " obs";
        // What learners see is the same observation narrowed to float32.
        ASSERT_EQ(out.groups[0].obs[i * 5 + k], static_cast<float>(obs[i * 5 + k])) << at;
      }
      ASSERT_TRUE(close(out.groups[0].reward[i], steps[train ? "reward_train" : "reward"][s][i].get<double>()))
          << at << " reward of vehicle " << i;
      global += out.groups[0].reward[i];
      ASSERT_TRUE(close(state["headway_m"][i].get<double>(), steps["headway_m"][s][i].get<double>())) << at;
      ASSERT_TRUE(close(state["velocity_mps"][i].get<double>(), steps["velocity_mps"][s][i].get<double>())) << at;
      ASSERT_TRUE(close(state["accel_mps2"][i].get<double>(), steps["accel_mps2"][s][i].get<double>())) << at;
    }
    ASSERT_TRUE(close(global, steps[train ? "global_reward_train" : "global_reward"][s].get<double>())) << at;
    eval_return += steps["global_reward"][s].get<double>();
    const nlohmann::json facts = env->step_facts();
    ASSERT_EQ(facts["collision"].get<bool>(), steps["collision"][s].get<bool>()) << at;
    ASSERT_EQ(facts["done"].get<bool>(), steps["done"][s].get<bool>()) << at;
    ASSERT_EQ(out.episode_end != 0, steps["done"][s].get<bool>()) << at;
    if (out.episode_end) {
      // The reference's done after a collision is covey's termination; t = 600 is truncation.
      EXPECT_EQ(out.groups[0].terminated[0] != 0, steps["collision"][s].get<bool>()) << at;
      EXPECT_EQ(out.groups[0].truncated[0] != 0, !steps["collision"][s].get<bool>()) << at;
    }
  }
  const nlohmann::json& summary = e.at("summary");
  EXPECT_EQ(static_cast<int64_t>(length), summary.at("n_steps").get<int64_t>()) << where;
  const int collision = factory.spec().metric_index("collision");
  const int r_bar = factory.spec().metric_index("r_bar");
  EXPECT_EQ(out.metrics[collision], summary.at("collision_step").is_null() ? 0.0 : 1.0) << where;
  EXPECT_TRUE(close(out.metrics[r_bar], summary.at("mean_step_global_reward_eval").get<double>())) << where;
  EXPECT_TRUE(close(eval_return, summary.at("episode_return_eval").get<double>())) << where;
}

TEST(CaccConformance, RecordedReferenceEpisodesMatchStepByStep) {
  const auto& episodes = recorded().at("episodes");
  ASSERT_EQ(episodes.size(), 8u);
  for (const auto& e : episodes) {
    replay_episode(e, false);
    replay_episode(e, true);
  }
}

TEST(CaccConformance, ReferenceSeedingGivesTheRecordedStartForTheRecordedSeed) {
  for (const auto& e : recorded().at("episodes")) {
    const std::string where = label(e);
    auto p = params(e, false);
    p["reference_seeding"] = "true";
    const EnvFactory factory("cacc/" + e.at("scenario").get<std::string>(), p);
    const auto env = factory.make();
    EnvOutputs out(factory.spec());
    env->reset(e.at("seed").get<uint64_t>(), out.slot);
    const nlohmann::json state = env->save_state();
    for (const char* field : {"headway_m", "velocity_mps", "accel_mps2"}) {
      for (size_t i = 0; i < state[field].size(); ++i) {
        EXPECT_EQ(state[field][i].get<double>(), e["initial_state"][field][i].get<double>()) << where << " " << field;
      }
    }
    const auto& leader = e.at("leader_velocity_mps");
    ASSERT_EQ(state["leader_velocity_mps"].size(), leader.size());
    for (size_t k = 0; k < leader.size(); ++k) {
      EXPECT_EQ(state["leader_velocity_mps"][k].get<double>(), leader[k].get<double>()) << where << " leader " << k;
    }
  }
}

// The scripted reference points, measured with the reference env over its 50 evaluation
// seeds (2000, 2010, ..., 2490), 8 vehicles: the best constant action (alpha = beta = 0.5 for
// every vehicle) scores R_bar -78.2 on catch-up and -478.1 on slow-down without a collision.
TEST(CaccConformance, TheBestConstantActionScoresTheReferenceRBarOnTheEvaluationSeeds) {
  for (const auto& [scenario, expected] : {std::pair{"catchup", -78.2}, std::pair{"slowdown", -478.1}}) {
    const EnvFactory factory(std::string("cacc/") + scenario, {{"reference_seeding", "true"}});
    const auto env = factory.make();
    EnvOutputs out(factory.spec());
    EnvActions actions(factory.spec());
    std::fill(actions.discrete[0].begin(), actions.discrete[0].end(), 3);
    double r_bar = 0, collisions = 0;
    for (uint64_t seed = 2000; seed < 2500; seed += 10) {
      env->reset(seed, out.slot);
      do {
        env->step(actions.slot, out.slot);
      } while (!out.episode_end);
      r_bar += out.metrics[factory.spec().metric_index("r_bar")] / 50;
      collisions += out.metrics[factory.spec().metric_index("collision")];
    }
    EXPECT_NEAR(r_bar, expected, 0.05) << scenario;
    EXPECT_EQ(collisions, 0) << scenario;
  }
}

}  // namespace
}  // namespace covey::testing
