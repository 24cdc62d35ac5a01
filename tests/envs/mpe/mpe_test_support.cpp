#include "tests/envs/mpe/mpe_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "covey/core/error.h"

namespace covey::testing::mpe {

nlohmann::json entity(const std::string& name, double x, double y, double vx, double vy) {
  return {{"name", name}, {"p_pos", {x, y}}, {"p_vel", {vx, vy}}};
}

nlohmann::json state_of(const std::vector<nlohmann::json>& entities, const std::string& goal) {
  nlohmann::json state;
  state["entities"] = entities;
  if (!goal.empty()) state["goal"] = goal;
  return state;
}

void load(SingleEnv& env, const nlohmann::json& state) {
  env.env->load_state(state);
  env.env->observe(env.outputs.slot);
}

void step_all(SingleEnv& env, int action) {
  nlohmann::json actions;
  for (const auto& group : env.env->spec().groups) {
    for (const auto& agent : group.agents) {
      if (group.action_space.is_discrete()) {
        actions[agent] = action;
      } else {
        actions[agent] = std::vector<float>(group.action_size(), 0.0f);
      }
    }
  }
  env.step(actions);
}

void expect_obs(const std::vector<float>& got, const std::vector<double>& expected, const std::string& what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k], static_cast<float>(expected[k])) << what << " obs[" << k << "]";
  }
}

nlohmann::json random_actions(const EnvSpec& spec, FastRandom& random) {
  nlohmann::json actions;
  for (const auto& group : spec.groups) {
    for (const auto& agent : group.agents) {
      if (group.action_space.is_discrete()) {
        actions[agent] = random.integer_below(group.action_space.n());
      } else {
        std::vector<float> a(group.action_size());
        for (auto& v : a) v = static_cast<float>(random.next_double());
        actions[agent] = a;
      }
    }
  }
  return actions;
}

std::vector<StepRecord> run(SingleEnv& env, const std::vector<nlohmann::json>& actions) {
  std::vector<StepRecord> records;
  for (const auto& a : actions) {
    env.step(a);
    StepRecord r;
    for (const auto& agent : env.env->spec().agent_names()) {
      r.obs[agent] = env.obs(agent);
      r.rewards[agent] = env.reward(agent);
    }
    r.metrics = env.outputs.metrics;
    records.push_back(std::move(r));
  }
  return records;
}

namespace {

std::vector<nlohmann::json> action_sequence(const EnvSpec& spec, int steps, uint64_t seed) {
  FastRandom random(seed);
  std::vector<nlohmann::json> actions;
  for (int t = 0; t < steps; ++t) actions.push_back(random_actions(spec, random));
  return actions;
}

Params with_continuous(Params params, bool continuous) {
  params["continuous_actions"] = continuous ? "true" : "false";
  return params;
}

}  // namespace

void expect_deterministic(const std::string& env_name, const Params& params) {
  for (bool continuous : {false, true}) {
    SCOPED_TRACE(continuous ? "continuous" : "discrete");
    SingleEnv a(env_name, with_continuous(params, continuous));
    SingleEnv b(env_name, with_continuous(params, continuous));
    const auto actions = action_sequence(a.env->spec(), 25, 99);
    a.reset(7);
    b.reset(7);
    EXPECT_EQ(a.env->save_state(), b.env->save_state());
    EXPECT_EQ(run(a, actions), run(b, actions));
    EXPECT_TRUE(a.outputs.episode_end) << "max_cycles=25 ends the episode";
    // Another seed starts elsewhere.
    b.reset(8);
    a.reset(7);
    EXPECT_NE(a.env->save_state()["entities"], b.env->save_state()["entities"]);
  }
}

void expect_round_trip(const std::string& env_name, const Params& params) {
  for (bool continuous : {false, true}) {
    SCOPED_TRACE(continuous ? "continuous" : "discrete");
    SingleEnv env(env_name, with_continuous(params, continuous));
    const auto actions = action_sequence(env.env->spec(), 25, 5);
    env.reset(3);
    run(env, {actions.begin(), actions.begin() + 5});
    // Through text, as a replay file would carry it.
    const nlohmann::json saved = nlohmann::json::parse(env.env->save_state().dump());
    const std::vector<nlohmann::json> rest(actions.begin() + 5, actions.end());
    const auto expected = run(env, rest);

    // The episode metrics so far travel in the state: stale output buffers must not matter.
    env.env->load_state(saved);
    EXPECT_EQ(env.env->save_state(), saved);
    std::fill(env.outputs.metrics.begin(), env.outputs.metrics.end(), -123.0);
    EXPECT_EQ(run(env, rest), expected);

    SingleEnv fresh(env_name, with_continuous(params, continuous));
    fresh.env->load_state(saved);
    EXPECT_EQ(run(fresh, rest), expected);
    EXPECT_EQ(fresh.truncated(fresh.env->spec().agent_names()[0]), true) << "the saved step count carries over";
  }
}

void expect_bad_states_rejected(const std::string& env_name, bool has_goal, const Params& params) {
  SingleEnv env(env_name, params);
  env.reset(11);
  const nlohmann::json good = env.env->save_state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string field;  // the error message must name it
    std::function<void(nlohmann::json&)> corrupt;
  };
  std::vector<Case> cases = {
      {"entities", [](nlohmann::json& s) { s.erase("entities"); }},
      {"entities", [](nlohmann::json& s) { s["entities"].erase(s["entities"].size() - 1); }},
      {"entities[1].p_pos", [](nlohmann::json& s) { s["entities"][1].erase("p_pos"); }},
      {"entities[0].name", [](nlohmann::json& s) { s["entities"][0]["name"] = "nobody_0"; }},
      {"entities[0].p_vel", [](nlohmann::json& s) { s["entities"][0]["p_vel"] = {0.0, 0.0, 0.0}; }},
      {"entities[0].c", [](nlohmann::json& s) { s["entities"][0]["c"].push_back(0.0); }},
      {"entities[2].p_pos[1]", [nan](nlohmann::json& s) { s["entities"][2]["p_pos"][1] = nan; }},
      {"entities[1].p_vel[0]", [](nlohmann::json& s) { s["entities"][1]["p_vel"][0] = "fast"; }},
  };
  if (has_goal) {
    cases.push_back({"goal", [](nlohmann::json& s) { s.erase("goal"); }});
    cases.push_back({"goal", [](nlohmann::json& s) { s["goal"] = "landmark_99"; }});
    cases.push_back({"goal", [](nlohmann::json& s) { s["goal"] = "agent_0"; }});
    cases.push_back({"goal", [](nlohmann::json& s) { s["goal"] = 1; }});
  }
  env.reset(12);  // the env now differs from `good`; a rejected load must keep this state
  const nlohmann::json before = env.env->save_state();
  for (const auto& c : cases) {
    nlohmann::json bad = good;
    c.corrupt(bad);
    try {
      env.env->load_state(bad);
      ADD_FAILURE() << "accepted a state with a bad " << c.field << ": " << bad.dump();
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.field), std::string::npos) << "message does not name " << c.field << ": " << message;
      if (c.field == "goal") {
        EXPECT_NE(message.find("landmark_0"), std::string::npos) << "message lists no valid goal: " << message;
      }
    }
    EXPECT_EQ(env.env->save_state(), before) << "a rejected load changed the env (" << c.field << ")";
  }
  env.env->load_state(good);
  EXPECT_EQ(env.env->save_state(), good);
}

}  // namespace covey::testing::mpe
