#include "covey/env/vector_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/random.h"
#include "tests/env/vector_env_support.h"

namespace covey {
namespace {

using testing::copy_actions;
using testing::same_bytes;
using testing::same_outputs;

// Random actions for every env: Discrete uniform, Box in [-0.5, 1.5] so that clipping happens.
void random_actions(VectorEnv& venv, FastRandom& random) {
  for (size_t g = 0; g < venv.spec().groups.size(); ++g) {
    const AgentGroup& group = venv.spec().groups[g];
    const int64_t count = venv.num_envs() * group.num_agents() * group.action_size();
    if (group.action_space.is_discrete()) {
      int32_t* a = venv.discrete_actions(static_cast<int>(g));
      for (int64_t i = 0; i < count; ++i) a[i] = static_cast<int32_t>(random.integer_below(group.action_space.n()));
    } else {
      float* a = venv.box_actions(static_cast<int>(g));
      for (int64_t i = 0; i < count; ++i) a[i] = static_cast<float>(random.uniform(-0.5, 1.5));
    }
  }
}

std::vector<std::string> saved_states(const VectorEnv& venv) {
  std::vector<std::string> states;
  for (int64_t k = 0; k < venv.num_envs(); ++k) states.push_back(venv.env(k).save_state().dump());
  return states;
}

// Copies every output buffer (the batch's observable state) through a second VectorEnv-free route.
struct Snapshot {
  explicit Snapshot(const VectorEnv& v) : states(saved_states(v)) {
    for (size_t g = 0; g < v.spec().groups.size(); ++g) groups.push_back(v.group(static_cast<int>(g)));
    state = v.state();
    final_state = v.final_state();
    metrics = v.metrics();
    final_metrics = v.final_metrics();
    positions = v.positions();
    episode_ended = v.episode_ended();
  }
  ::testing::AssertionResult unchanged(const VectorEnv& v) const {
    const Snapshot now(v);
    for (size_t g = 0; g < groups.size(); ++g) {
      const auto &a = groups[g], &b = now.groups[g];
      if (!same_bytes(a.obs, b.obs) || !same_bytes(a.final_obs, b.final_obs) || !same_bytes(a.reward, b.reward) ||
          !same_bytes(a.terminated, b.terminated) || !same_bytes(a.truncated, b.truncated) ||
          !same_bytes(a.active, b.active) || !same_bytes(a.final_active, b.final_active) ||
          !same_bytes(a.action_mask, b.action_mask)) {
        return ::testing::AssertionFailure() << "group " << g << " outputs changed";
      }
    }
    if (!same_bytes(state, now.state) || !same_bytes(final_state, now.final_state) ||
        !same_bytes(metrics, now.metrics) || !same_bytes(final_metrics, now.final_metrics) ||
        !same_bytes(positions, now.positions) || !same_bytes(episode_ended, now.episode_ended)) {
      return ::testing::AssertionFailure() << "batch outputs changed";
    }
    if (states != now.states) return ::testing::AssertionFailure() << "an env's state changed";
    return ::testing::AssertionSuccess();
  }
  std::vector<std::string> states;
  std::vector<VectorEnv::Group> groups;
  std::vector<float> state, final_state, positions;
  std::vector<double> metrics, final_metrics;
  std::vector<uint8_t> episode_ended;
};

std::string error_of(VectorEnv& venv) {
  try {
    venv.step();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VectorEnv, BadDiscreteActionInEnv5RejectsTheBatchAndStepsNoEnv) {
  const EnvFactory factory("mpe/simple_spread", {});
  VectorEnv venv(factory, 8, 5, 2);
  FastRandom random(1);
  for (int i = 0; i < 3; ++i) {
    random_actions(venv, random);
    venv.step();
  }
  random_actions(venv, random);
  venv.discrete_actions(0)[5 * 3 + 1] = 7;  // env 5, agent_1
  const Snapshot before(venv);
  const std::string e = error_of(venv);
  EXPECT_NE(e.find("agent_1 in env 5 is 7"), std::string::npos) << e;
  EXPECT_TRUE(before.unchanged(venv));
  venv.discrete_actions(0)[5 * 3 + 1] = -3;
  EXPECT_NE(error_of(venv).find("agent_1 in env 5 is -3"), std::string::npos);
  EXPECT_TRUE(before.unchanged(venv));
  venv.discrete_actions(0)[5 * 3 + 1] = 2;
  EXPECT_NO_THROW(venv.step());
}

TEST(VectorEnv, NonFiniteBoxActionRejectsTheBatchAndOutOfBoundsOnesAreClipped) {
  const EnvFactory factory("mpe/simple_spread", {{"continuous_actions", "true"}});
  VectorEnv venv(factory, 8, 5, 2);
  FastRandom random(1);
  random_actions(venv, random);
  venv.step();
  random_actions(venv, random);
  float* a = venv.box_actions(0);
  a[(5 * 3 + 2) * 5 + 3] = std::numeric_limits<float>::quiet_NaN();  // env 5, agent_2, element 3
  const Snapshot before(venv);
  const std::string e = error_of(venv);
  EXPECT_NE(e.find("agent_2 in env 5 element 3 is nan"), std::string::npos) << e;
  EXPECT_TRUE(before.unchanged(venv));
  a[(5 * 3 + 2) * 5 + 3] = std::numeric_limits<float>::infinity();
  EXPECT_NE(error_of(venv).find("agent_2 in env 5 element 3 is inf"), std::string::npos);
  EXPECT_TRUE(before.unchanged(venv));

  a[(5 * 3 + 2) * 5 + 3] = 7.5f;
  a[0] = -2.0f;
  EXPECT_NO_THROW(venv.step());
  EXPECT_EQ(a[(5 * 3 + 2) * 5 + 3], 1.0f);
  EXPECT_EQ(a[0], 0.0f);
}

TEST(VectorEnv, StrictActionsRejectOutOfBoundsBoxValues) {
  const EnvFactory factory("mpe/simple_spread", {{"continuous_actions", "true"}, {"strict_actions", "true"}});
  VectorEnv venv(factory, 8, 5, 1);
  std::fill(venv.box_actions(0), venv.box_actions(0) + 8 * 3 * 5, 0.5f);
  venv.box_actions(0)[(5 * 3 + 0) * 5 + 1] = 1.25f;
  const Snapshot before(venv);
  EXPECT_NE(error_of(venv).find("agent_0 in env 5 element 1 is 1.25, outside [0, 1] (strict_actions)"),
            std::string::npos);
  EXPECT_TRUE(before.unchanged(venv));
}

TEST(VectorEnv, SameSeedSameRunDifferentSeedDifferentRun) {
  const EnvFactory factory("mpe/simple_tag", {});
  VectorEnv a(factory, 16, 9, 1), b(factory, 16, 9, 2), c(factory, 16, 10, 1);
  EXPECT_FALSE(same_bytes(a.group(0).obs, c.group(0).obs));
  FastRandom random(4);
  for (int step = 0; step < 60; ++step) {
    random_actions(a, random);
    copy_actions(a, b);
    copy_actions(a, c);
    a.step();
    b.step();
    c.step();
    ASSERT_TRUE(same_outputs(a, b)) << "step " << step;
    EXPECT_FALSE(same_bytes(a.group(0).obs, c.group(0).obs)) << "step " << step;
  }
  // Each env's stream is its own: envs of one batch start differently.
  const int64_t size = a.spec().groups[0].num_agents() * a.spec().groups[0].obs_size();
  a.reset();
  EXPECT_NE(std::memcmp(a.group(0).obs.data(), a.group(0).obs.data() + size, size * sizeof(float)), 0);
}

TEST(VectorEnv, ResetRestartsEpisodeZeroOfEveryEnv) {
  const EnvFactory factory("mpe/simple_spread", {});
  VectorEnv fresh(factory, 5, 21, 1), used(factory, 5, 3, 2);
  FastRandom random(2);
  for (int step = 0; step < 30; ++step) {
    random_actions(used, random);
    used.step();
  }
  used.reset(21);
  EXPECT_TRUE(same_outputs(fresh, used));
}

TEST(VectorEnv, RejectsEmptyBatchesAndThreadlessPools) {
  const EnvFactory factory("mpe/simple_spread", {});
  EXPECT_THROW(VectorEnv(factory, 0, 1, 1), InputError);
  EXPECT_THROW(VectorEnv(factory, 4, 1, 0), InputError);
}

}  // namespace
}  // namespace covey
