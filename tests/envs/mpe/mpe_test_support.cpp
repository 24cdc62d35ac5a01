#include "tests/envs/mpe/mpe_test_support.h"

#include <gtest/gtest.h>

#include <functional>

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

void expect_groups(const std::string& env_name, const std::vector<ExpectedGroup>& groups, const Params& params) {
  for (bool continuous : {false, true}) {
    SCOPED_TRACE(continuous ? "continuous" : "discrete");
    Params p = params;
    p["continuous_actions"] = continuous ? "true" : "false";
    SingleEnv env(env_name, p);
    const EnvSpec& spec = env.env->spec();
    ASSERT_EQ(spec.groups.size(), groups.size());
    int64_t state = 0;
    for (size_t g = 0; g < groups.size(); ++g) {
      EXPECT_EQ(spec.groups[g].name, groups[g].name);
      EXPECT_EQ(spec.groups[g].agents, groups[g].agents);
      EXPECT_EQ(spec.groups[g].obs_size(), groups[g].obs_size) << groups[g].name;
      EXPECT_EQ(spec.groups[g].action_space, continuous ? groups[g].box : groups[g].discrete) << groups[g].name;
      state += groups[g].obs_size * static_cast<int64_t>(groups[g].agents.size());
    }
    EXPECT_EQ(spec.state_size(), state);
  }
}

void expect_obs(const std::vector<float>& got, const std::vector<double>& expected, const std::string& what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k], static_cast<float>(expected[k])) << what << " obs[" << k << "]";
  }
}

void expect_bad_states_rejected(const std::string& env_name, bool has_goal, const Params& params) {
  SingleEnv env(env_name, params);
  env.reset(11);
  const nlohmann::json good = env.env->save_state();
  struct Case {
    std::string field;  // the error message must name it
    std::function<void(nlohmann::json&)> corrupt;
  };
  std::vector<Case> cases = {
      {"entities", [](nlohmann::json& s) { s.erase("entities"); }},
      {"entities[1].p_pos", [](nlohmann::json& s) { s["entities"][1].erase("p_pos"); }},
      {"entities[0].name", [](nlohmann::json& s) { s["entities"][0]["name"] = "nobody_0"; }},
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
