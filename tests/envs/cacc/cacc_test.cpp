// CACC on hand-built states: the OVM, the headway update, the reward variants, the collision
// freeze and the done rule, episode metrics, and the bad states only CACC can tell (what every env
// must do is tests/env/contract_test.cpp's).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/envs/cacc/platoon.h"

namespace covey::testing {
namespace {

using cacc::Platoon;

// Two vehicles behind a leader at 15 m/s.
Platoon two_vehicles(double h0, double v0, double h1, double v1) {
  Platoon p = cacc::initial_platoon(cacc::Scenario::kCatchup, 2, 0.0);
  p.headway = {h0, h1};
  p.velocity = {v0, v1};
  p.refresh_desired_speed();
  return p;
}

// One platoon step of two vehicles, with both reward variants.
struct StepRewards {
  double eval[2];
  double train[2];
};
StepRewards step_two(Platoon& p, int32_t a0, int32_t a1) {
  cacc::StepScratch scratch;
  const int32_t actions[2] = {a0, a1};
  StepRewards r{};
  cacc::step(p, actions, scratch, r.eval, r.train);
  return r;
}

nlohmann::json state_of(const Platoon& p) {
  return {{"headway_m", p.headway},
          {"velocity_mps", p.velocity},
          {"accel_mps2", p.accel},
          {"leader_velocity_mps", p.leader_velocity}};
}

TEST(CaccPlatoon, OvmSpeedIsZeroBelowTheStopHeadwayFullAboveTheGoHeadwayAndACosineBetween) {
  EXPECT_EQ(cacc::ovm_speed(3.0), 0.0);
  EXPECT_EQ(cacc::ovm_speed(5.0), 0.0);
  EXPECT_EQ(cacc::ovm_speed(35.0), 30.0);
  EXPECT_EQ(cacc::ovm_speed(80.0), 30.0);
  EXPECT_NEAR(cacc::ovm_speed(20.0), 15.0, 1e-12);  // halfway: 15 * (1 - cos(pi/2))
  EXPECT_DOUBLE_EQ(cacc::ovm_speed(12.5), 15.0 * (1 - std::cos(std::numbers::pi / 4)));
}

TEST(CaccPlatoon, AStepAppliesTheOvmClipsAccelerationAndUpdatesHeadwaysTrapezoidally) {
  // Vehicle 0: h = 30, v = 10, action 3 (alpha = beta = 0.5): u = 0.5*(vh(30)-10) + 0.5*(15-10)
  // is far above 2.5, so v' = 10.25 and the realised u is 2.5. Vehicle 1: action 0, u = 0.
  Platoon p = two_vehicles(30.0, 10.0, 20.0, 12.0);
  const auto [eval, train] = step_two(p, 3, 0);
  EXPECT_DOUBLE_EQ(p.velocity[0], 10.25);
  EXPECT_NEAR(p.accel[0], 2.5, 1e-12);
  EXPECT_EQ(p.velocity[1], 12.0);
  EXPECT_EQ(p.accel[1], 0.0);
  // h0' = 30 + 0.05*(15 + 15 - 10 - 10.25); h1' = 20 + 0.05*(10 + 10.25 - 12 - 12).
  EXPECT_DOUBLE_EQ(p.headway[0], 30 + 0.05 * (15 + 15 - 10 - 10.25));
  EXPECT_DOUBLE_EQ(p.headway[1], 20 + 0.05 * (10 + 10.25 - 12 - 12));
  EXPECT_EQ(p.t, 1);
  // Rewards on the post-step state; no close-headway term while h >= 10.
  const double r0 = -std::pow(p.headway[0] - 20, 2) - std::pow(p.velocity[0] - 15, 2) - 0.1 * std::pow(p.accel[0], 2);
  EXPECT_NEAR(eval[0], r0, 1e-9);
  EXPECT_EQ(train[0], eval[0]);
}

TEST(CaccPlatoon, VelocityIsClippedToTheSpeedLimitAndTheRealisedAccelerationFollows) {
  Platoon p = two_vehicles(40.0, 37.0, 20.0, 15.0);
  step_two(p, 0, 0);
  EXPECT_EQ(p.velocity[0], 30.0);
  EXPECT_NEAR(p.accel[0], -70.0, 1e-9);  // (30 - 37) / 0.1: beyond accel_min, as the reference has it
  double obs[cacc::kObsSize];
  cacc::observe(p, 0, obs);
  EXPECT_NEAR(obs[4], -28.0, 1e-9);  // u / 2.5, not clipped
}

TEST(CaccPlatoon, TheTrainingRewardAddsTheCloseHeadwayTermBelowTenMetres) {
  Platoon p = two_vehicles(20.0, 15.0, 6.0, 15.0);
  const auto [eval, train] = step_two(p, 0, 0);
  EXPECT_EQ(p.headway[1], 6.0);
  EXPECT_DOUBLE_EQ(eval[1], -(14.0 * 14.0));
  EXPECT_DOUBLE_EQ(train[1], -(14.0 * 14.0) - 5 * 16.0);
  EXPECT_EQ(train[0], eval[0]);
}

TEST(CaccPlatoon, ACollisionFreezesTheStateAndPaysMinusOneThousandUntilTheEpisodeEnds) {
  const EnvFactory factory("cacc/catchup", {{"n_vehicle", "2"}});
  const auto env = factory.make();
  Platoon p = two_vehicles(20.0, 15.0, 1.2, 20.0);  // vehicle 1 closes in on vehicle 0
  nlohmann::json start = state_of(p);
  start["t"] = 55;
  env->load_state(start);
  EnvOutputs out(factory.spec());
  EnvActions actions(factory.spec());
  actions.discrete[0] = {0, 0};
  env->step(actions.slot, out.slot);  // h1' = 1.2 + 0.05*(15 + 15 - 20 - 20) = 0.7 < 1
  EXPECT_TRUE(env->step_facts()["collision"].get<bool>());
  EXPECT_EQ(out.groups[0].reward[0], -1000.0);
  EXPECT_EQ(out.groups[0].reward[1], -1000.0);
  const nlohmann::json frozen = env->save_state();
  for (int t = 57; t <= 60; ++t) {
    ASSERT_EQ(out.episode_end, 0) << t;
    env->step(actions.slot, out.slot);
    EXPECT_EQ(out.groups[0].reward[1], -1000.0);
    EXPECT_EQ(env->save_state()["headway_m"], frozen["headway_m"]) << "frozen at t=" << t;
    EXPECT_EQ(env->save_state()["t"].get<int64_t>(), t);
  }
  // t = 60 is a multiple of 60: the reference's done, covey's termination.
  EXPECT_EQ(out.episode_end, 1);
  EXPECT_EQ(out.groups[0].terminated[0], 1);
  EXPECT_EQ(out.groups[0].truncated[0], 0);
  EXPECT_EQ(out.metrics[factory.spec().metric_index("collision")], 1.0);
  EXPECT_TRUE(env->step_facts()["done"].get<bool>());
}

TEST(CaccPlatoon, WithCollisionEndsEpisodeTheCollisionStepTerminatesTheEpisode) {
  const EnvFactory factory("cacc/catchup", {{"n_vehicle", "2"}, {"collision_ends_episode", "true"}});
  const auto env = factory.make();
  nlohmann::json start = state_of(two_vehicles(20.0, 15.0, 1.2, 20.0));
  start["t"] = 55;
  env->load_state(start);
  EnvOutputs out(factory.spec());
  EnvActions actions(factory.spec());
  actions.discrete[0] = {0, 0};
  env->step(actions.slot, out.slot);  // the collision of the test above, at t = 56
  EXPECT_EQ(out.episode_end, 1);
  EXPECT_EQ(out.groups[0].terminated[1], 1);
  EXPECT_EQ(out.groups[0].truncated[1], 0);
  EXPECT_EQ(out.groups[0].reward[1], -1000.0);
  EXPECT_EQ(out.metrics[factory.spec().metric_index("collision")], 1.0);
}

TEST(CaccEnv, AnEpisodeWithoutCollisionIsTruncatedAtSixHundredSteps) {
  const EnvFactory factory("cacc/catchup", {{"n_vehicle", "4"}});
  const auto env = factory.make();
  EnvOutputs out(factory.spec());
  EnvActions actions(factory.spec());
  env->reset(3, out.slot);
  actions.discrete[0] = {3, 3, 3, 3};  // the best constant action: it never collides on catch-up
  int steps = 0;
  double reward_sum = 0;  // every vehicle's reward (the evaluation variant), every step
  while (!out.episode_end) {
    env->step(actions.slot, out.slot);
    ++steps;
    for (int i = 0; i < 4; ++i) reward_sum += out.groups[0].reward[i];
  }
  EXPECT_EQ(steps, 600);
  EXPECT_EQ(out.groups[0].truncated[3], 1);
  EXPECT_EQ(out.groups[0].terminated[3], 0);
  const auto& spec = factory.spec();
  EXPECT_EQ(out.metrics[spec.metric_index("collision")], 0.0);
  // R_bar is the mean over the episode's steps of the global reward, the sum of the vehicles'.
  EXPECT_NEAR(out.metrics[spec.metric_index("r_bar")], reward_sum / 600, 1e-9 * std::abs(reward_sum / 600));
  EXPECT_GT(out.metrics[spec.metric_index("mean_speed_mps")], 14.0);
  EXPECT_LT(out.metrics[spec.metric_index("mean_speed_mps")], 17.0);
  EXPECT_NEAR(out.metrics[spec.metric_index("mean_headway_m")], 20.0, 2.0);
}

// What covey render draws (CaccEnv::frame()): the platoon's state, with the leader's speed now in
// place of its whole profile.
TEST(CaccEnv, AFrameIsTheStateWithTheLeadersSpeedNow) {
  const EnvFactory factory("cacc/slowdown", {});
  const auto env = factory.make();
  EnvOutputs out(factory.spec());
  EnvActions actions(factory.spec());
  env->reset(5, out.slot);
  for (int t = 0; t < 7; ++t) env->step(actions.slot, out.slot);
  const nlohmann::json frame = env->frame(), state = env->save_state();
  EXPECT_EQ(frame["t"], 7);
  for (const char* key : {"collision", "headway_m", "velocity_mps", "accel_mps2"}) EXPECT_EQ(frame[key], state[key]) << key;
  EXPECT_EQ(frame["leader_velocity_mps"], state["leader_velocity_mps"][7]);
  EXPECT_EQ(frame.size(), 6u);
}

TEST(CaccEnv, ResetsAreSeededAndTheStartsFollowTheScenarios) {
  const EnvFactory catchup("cacc/catchup", {});
  const EnvFactory slowdown("cacc/slowdown", {});
  EnvOutputs out(catchup.spec());
  const auto a = catchup.make(), b = catchup.make(), s = slowdown.make();
  a->reset(11, out.slot);
  b->reset(12, out.slot);
  EXPECT_NE(a->save_state()["headway_m"], b->save_state()["headway_m"]);
  const nlohmann::json c = a->save_state();
  EXPECT_GE(c["headway_m"][0].get<double>(), 30.0);
  EXPECT_LT(c["headway_m"][0].get<double>(), 50.0);
  for (int i = 1; i < 8; ++i) EXPECT_EQ(c["headway_m"][i].get<double>(), 20.0);
  s->reset(11, out.slot);
  const nlohmann::json d = s->save_state();
  const double v = d["velocity_mps"][0].get<double>();
  EXPECT_GE(v, 22.5);
  EXPECT_LT(v, 37.5);
  EXPECT_EQ(d["leader_velocity_mps"][0].get<double>(), v);
  EXPECT_EQ(d["leader_velocity_mps"][299].get<double>(), 15.0);
  EXPECT_EQ(d["leader_velocity_mps"][600].get<double>(), 15.0);
}

TEST(CaccEnv, BadStatesAreRejectedNamingTheFieldAndLeaveTheEnvUnchanged) {
  const EnvFactory factory("cacc/catchup", {{"n_vehicle", "2"}});
  const auto env = factory.make();
  EnvOutputs out(factory.spec());
  env->reset(1, out.slot);
  const nlohmann::json before = env->save_state();
  const nlohmann::json good = state_of(two_vehicles(20, 15, 20, 15));
  auto expect_error = [&](nlohmann::json state, const std::string& text) {
    try {
      env->load_state(state);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_EQ(env->save_state(), before) << text;
  };
  // Wrong types, sizes and NaN are the env contract test's; these are CACC's own.
  nlohmann::json s = good;
  s.erase("headway_m");
  expect_error(s, "headway_m");
  s = good;
  s["velocity_mps"] = {15.0, -1.0};
  expect_error(s, "velocity_mps[1]");
  s = good;
  s["leader_velocity_mps"][7] = -0.5;
  expect_error(s, "leader_velocity_mps[7]");
  s = good;
  s["t"] = 600;
  expect_error(s, "t must be an integer in [0, 600)");
}

// A vehicle observes only itself, so its entity set is one "self" entity holding exactly its
// observation tuple, for every vehicle, at every step, in both scenarios.
TEST(CaccEnv, TheEntitySetIsTheVehicleItselfAsItsObservationShowsIt) {
  for (const char* name : {"cacc/catchup", "cacc/slowdown"}) {
    const EnvFactory factory(name, {{"n_vehicle", "4"}});
    const AgentGroup& group = factory.spec().groups[0];
    ASSERT_EQ(group.entities.max_entities, 1);
    ASSERT_EQ(group.entities.feature_size(), cacc::kObsSize);
    ASSERT_EQ(group.entities.kinds, std::vector<std::string>{"self"});
    const auto env = factory.make();
    EnvOutputs out(factory.spec());
    EnvActions actions(factory.spec());
    env->reset(3, out.slot);
    for (int t = 0; t < 80; ++t) {
      const auto& g = out.groups[0];
      for (int i = 0; i < 4; ++i) {
        for (int k = 0; k < cacc::kObsSize; ++k) {
          ASSERT_EQ(g.entities[i * cacc::kObsSize + k], g.obs[i * cacc::kObsSize + k]) << name << " t " << t;
        }
        ASSERT_EQ(g.entity_mask[i], 1);
        ASSERT_EQ(g.entity_kind[i], 0);
      }
      for (int i = 0; i < 4; ++i) actions.discrete[0][i] = (t + i) % 4;
      env->step(actions.slot, out.slot);
    }
  }
}

TEST(CaccEnv, NumpySumMatchesNumpysPairwiseOrder) {
  // Eight values whose sum depends on the order: numpy adds them as ((a0+a1)+(a2+a3))+((a4+a5)+(a6+a7)).
  const double x[8] = {1e16, 1.0, -1e16, 1.0, 1.0, 1.0, 1.0, 1.0};
  EXPECT_EQ(cacc::numpy_sum(x, 8), ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7])));
  double sequential = 0;
  for (double v : x) sequential += v;
  EXPECT_NE(cacc::numpy_sum(x, 8), sequential);
  const double y[3] = {0.1, 0.2, 0.3};
  EXPECT_EQ(cacc::numpy_sum(y, 3), (0.1 + 0.2) + 0.3);
}

}  // namespace
}  // namespace covey::testing
