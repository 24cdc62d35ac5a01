#include "covey/env/vector_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/random.h"

namespace covey {
namespace {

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

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every output buffer of a VectorEnv, bit for bit (the action buffers are inputs, left out).
::testing::AssertionResult same_outputs(const VectorEnv& x, const VectorEnv& y) {
  for (size_t g = 0; g < x.spec().groups.size(); ++g) {
    const auto& a = x.group(static_cast<int>(g));
    const auto& b = y.group(static_cast<int>(g));
    if (!same_bytes(a.obs, b.obs)) return ::testing::AssertionFailure() << "group " << g << " obs";
    if (!same_bytes(a.final_obs, b.final_obs)) return ::testing::AssertionFailure() << "group " << g << " final_obs";
    if (!same_bytes(a.reward, b.reward)) return ::testing::AssertionFailure() << "group " << g << " reward";
    if (!same_bytes(a.terminated, b.terminated)) return ::testing::AssertionFailure() << "group " << g << " terminated";
    if (!same_bytes(a.truncated, b.truncated)) return ::testing::AssertionFailure() << "group " << g << " truncated";
    if (!same_bytes(a.active, b.active)) return ::testing::AssertionFailure() << "group " << g << " active";
    if (!same_bytes(a.final_active, b.final_active)) return ::testing::AssertionFailure() << "group " << g << " final_active";
    if (!same_bytes(a.action_mask, b.action_mask)) return ::testing::AssertionFailure() << "group " << g << " action_mask";
  }
  if (!same_bytes(x.state(), y.state())) return ::testing::AssertionFailure() << "state";
  if (!same_bytes(x.final_state(), y.final_state())) return ::testing::AssertionFailure() << "final_state";
  if (!same_bytes(x.metrics(), y.metrics())) return ::testing::AssertionFailure() << "metrics";
  if (!same_bytes(x.final_metrics(), y.final_metrics())) return ::testing::AssertionFailure() << "final_metrics";
  if (!same_bytes(x.positions(), y.positions())) return ::testing::AssertionFailure() << "positions";
  if (!same_bytes(x.episode_ended(), y.episode_ended())) return ::testing::AssertionFailure() << "episode_ended";
  return ::testing::AssertionSuccess();
}

// Copies one VectorEnv's action buffers into another of the same spec and size.
void copy_actions(VectorEnv& from, VectorEnv& to) {
  for (size_t g = 0; g < from.spec().groups.size(); ++g) {
    const auto& group = from.group(static_cast<int>(g));
    if (!group.discrete_actions.empty()) {
      std::memcpy(to.discrete_actions(static_cast<int>(g)), group.discrete_actions.data(),
                  group.discrete_actions.size() * sizeof(int32_t));
    } else {
      std::memcpy(to.box_actions(static_cast<int>(g)), group.box_actions.data(), group.box_actions.size() * sizeof(float));
    }
  }
}

struct Case {
  const char* env;
  std::map<std::string, std::string> params;
  int steps = 120;
  int64_t episodes_per_env = 4;  // at least this many end in every env, on average
};

TEST(VectorEnv, BuffersAreBitIdenticalForOneTwoAndThreeThreads) {
  const Case cases[] = {{"mpe/simple_spread", {}},
                        {"mpe/simple_tag", {}},
                        {"mpe/simple_spread", {{"continuous_actions", "true"}, {"max_cycles", "13"}}},
                        {"cacc/catchup", {{"n_vehicle", "4"}}, 700, 1}};
  for (const auto& c : cases) {
    const EnvFactory factory(c.env, c.params);
    for (int64_t num_envs : {7, 64}) {
      VectorEnv one(factory, num_envs, 42, 1), two(factory, num_envs, 42, 2), three(factory, num_envs, 42, 3);
      ASSERT_TRUE(same_outputs(one, two));
      ASSERT_TRUE(same_outputs(one, three));
      FastRandom random(7);
      int64_t ended = 0;
      for (int step = 0; step < c.steps; ++step) {
        random_actions(one, random);
        copy_actions(one, two);
        copy_actions(one, three);
        one.step();
        two.step();
        three.step();
        ASSERT_TRUE(same_outputs(one, two)) << c.env << " B=" << num_envs << " step " << step;
        ASSERT_TRUE(same_outputs(one, three)) << c.env << " B=" << num_envs << " step " << step;
        for (uint8_t e : one.episode_ended()) ended += e;
      }
      EXPECT_GE(ended, c.episodes_per_env * num_envs) << c.env << ": auto-reset must be exercised";
    }
  }
}

// One env stepped by hand alongside env k of a batch.
struct Shadow {
  Shadow(const EnvFactory& factory, uint64_t seed) : env(factory.make()), out(env->spec()) { env->reset(seed, out.slot); }
  std::unique_ptr<Env> env;
  EnvOutputs out;
};

TEST(VectorEnv, AutoResetKeepsTheFinalStepAndStartsTheNextEpisodeFromItsDerivedSeed) {
  const EnvFactory factory("mpe/simple_tag", {{"max_cycles", "5"}});
  const EnvSpec& spec = factory.spec();
  const int64_t num_envs = 4;
  const uint64_t seed = 11;
  VectorEnv venv(factory, num_envs, seed, 2);
  std::vector<std::unique_ptr<Shadow>> shadows;
  for (int64_t k = 0; k < num_envs; ++k) shadows.push_back(std::make_unique<Shadow>(factory, derive_seed(seed, k, 0)));
  FastRandom random(3);
  for (int step = 1; step <= 12; ++step) {
    random_actions(venv, random);
    venv.step();
    const bool end = step % 5 == 0;
    for (int64_t k = 0; k < num_envs; ++k) {
      Shadow& s = *shadows[k];
      ActionSlot actions(spec.groups.size());
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        actions[g].discrete = venv.group(static_cast<int>(g)).discrete_actions.data() + k * spec.groups[g].num_agents();
      }
      s.env->step(actions, s.out.slot);
      ASSERT_EQ(venv.episode_ended()[k], end) << "step " << step << " env " << k;
      ASSERT_EQ(s.out.episode_end, end);
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        const auto& b = venv.group(static_cast<int>(g));
        const int64_t agents = spec.groups[g].num_agents();
        const int64_t obs = agents * spec.groups[g].obs_size();
        // Rewards and flags are the finished step's, whether or not the env was reset.
        EXPECT_EQ(std::memcmp(b.reward.data() + k * agents, s.out.groups[g].reward.data(), agents * sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(b.truncated.data() + k * agents, s.out.groups[g].truncated.data(), agents), 0);
        EXPECT_EQ(std::memcmp(b.terminated.data() + k * agents, s.out.groups[g].terminated.data(), agents), 0);
        const float* seen = (end ? b.final_obs.data() : b.obs.data()) + k * obs;
        EXPECT_EQ(std::memcmp(seen, s.out.groups[g].obs.data(), obs * sizeof(float)), 0) << "step " << step;
        if (end) {
          EXPECT_EQ(std::memcmp(b.final_active.data() + k * agents, s.out.groups[g].active.data(), agents), 0);
        }
      }
      const int64_t state = spec.state_size(), metrics = spec.num_metrics();
      if (end) {
        EXPECT_EQ(std::memcmp(venv.final_state().data() + k * state, s.out.state.data(), state * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(venv.final_metrics().data() + k * metrics, s.out.metrics.data(), metrics * sizeof(double)),
                  0);
        // The next episode: a fresh env reset with derive_seed(seed, k, e) shows the same start.
        const uint64_t next = derive_seed(seed, k, step / 5);
        shadows[k] = std::make_unique<Shadow>(factory, next);
        EXPECT_EQ(venv.episodes_started(k), step / 5 + 1);
      }
      Shadow& now = *shadows[k];
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        const int64_t obs = spec.groups[g].num_agents() * spec.groups[g].obs_size();
        EXPECT_EQ(std::memcmp(venv.group(static_cast<int>(g)).obs.data() + k * obs, now.out.groups[g].obs.data(),
                              obs * sizeof(float)),
                  0)
            << "step " << step << " env " << k;
      }
      EXPECT_EQ(std::memcmp(venv.state().data() + k * state, now.out.state.data(), state * sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(venv.metrics().data() + k * metrics, now.out.metrics.data(), metrics * sizeof(double)), 0);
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
