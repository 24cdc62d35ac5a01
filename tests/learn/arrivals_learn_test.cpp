// Agents that end while their episode goes on, as the learners' storage sees them (toy/arrivals:
// agents leave (terminated) or reach their own time limit (truncated), and new agents take their
// slots at the next step). The rollout and the replay must not count an ended agent's extra step,
// must bootstrap an agent's own truncation from its final observation and not its termination,
// must not carry a value or a recurrent state from one agent to the next in its slot.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <vector>

#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"
#include "covey/policy/acting.h"
#include "covey/rl/replay.h"
#include "covey/rl/rollout.h"
#include "covey/rl/runner.h"

namespace covey::rl {
namespace {

const std::map<std::string, std::string> kArrivals = {{"slots", "2"}, {"steps", "8"}, {"lifespan", "3"}};
constexpr int32_t kLeave = 2;

// What the env said after each step, recorded by stepping a second VectorEnv with the same seed
// and the actions the first one took.
struct Flags {
  std::vector<std::vector<uint8_t>> acting_before, acting_after, terminated, truncated;
  std::vector<uint8_t> ended;
};

TEST(ArrivalsRollout, EndedAgentsStopActingOwnTruncationsBootstrapAndNewAgentsStartAfresh) {
  torch::manual_seed(3);
  const EnvFactory factory("toy/arrivals", kArrivals);
  const auto& group = factory.spec().groups[0];
  nn::ActorCriticOptions o;
  o.num_agents = 2;
  o.obs_size = group.obs_size();
  o.state_size = factory.spec().state_size();
  o.action_space = group.action_space;
  o.hidden = 8;
  o.recurrent = true;
  std::vector<nn::GroupActorCritic> models{nn::GroupActorCritic(o)};
  const int64_t steps = 24;
  std::vector<GroupRollout> rollouts{GroupRollout(group, models[0], steps, 1, torch::kCPU)};
  OnPolicyRunner runner(factory, 1, 1, 11, {GroupControl{}}, torch::kCPU);
  runner.collect(models, rollouts);
  const GroupRollout& r = rollouts[0];

  VectorEnv env(factory, 1, 11);
  Flags f;
  for (int64_t t = 0; t < steps; ++t) {
    f.acting_before.push_back(env.group(0).acting);
    for (int i = 0; i < 2; ++i) env.discrete_actions(0)[i] = static_cast<int32_t>(r.actions[t][0][i].item<int64_t>());
    env.step();
    f.acting_after.push_back(env.group(0).acting);
    f.terminated.push_back(env.group(0).terminated);
    f.truncated.push_back(env.group(0).truncated);
    f.ended.push_back(env.episode_ended()[0]);
  }
  int own_truncations = 0, leaves = 0, idle = 0;
  for (int64_t t = 0; t < steps; ++t) {
    for (int i = 0; i < 2; ++i) {
      SCOPED_TRACE("step " + std::to_string(t) + " slot " + std::to_string(i));
      const float acted = f.acting_before[t][i];
      const bool ended = f.ended[t], term = f.terminated[t][i], trunc = f.truncated[t][i];
      EXPECT_EQ(r.active[t][0][i].item<float>(), acted);
      EXPECT_EQ(r.continues[t][0][i].item<float>(), ended ? 0.0f : static_cast<float>(f.acting_after[t][i]));
      EXPECT_EQ(r.truncated[t][0][i].item<float>(), acted && !term && (ended || trunc) ? 1.0f : 0.0f);
      if (acted && trunc && !ended) {
        ++own_truncations;
        // Its bootstrap is its own final observation: what the critic reads at the next step.
        EXPECT_TRUE(torch::equal(r.final_critic_in[t][0][i], r.critic_in[t + 1][0][i]));
      }
      if (acted && term) ++leaves;
      if (!acted) ++idle;
      // A slot's recurrent state is zero after its agent ended or where it did not act, so the
      // next agent in the slot starts from zero.
      if (t + 1 < steps && (!acted || r.continues[t][0][i].item<float>() == 0.0f)) {
        EXPECT_EQ(r.actor_h[t + 1][0][i].abs().max().item<float>(), 0.0f);
        EXPECT_EQ(r.critic_h[t + 1][0][i].abs().max().item<float>(), 0.0f);
      }
    }
  }
  // The seed gives every case at least once.
  EXPECT_GT(own_truncations, 0);
  EXPECT_GT(leaves, 0);
  EXPECT_GT(idle, 0);
}

TEST(ArrivalsReplay, AnOwnTruncationBootstrapsFromTheFinalObservationUnlessItCountsAsATermination) {
  const EnvFactory factory("toy/arrivals", kArrivals);
  VectorEnv env(factory, 1, 5);
  TransitionReplay replay(factory.spec(), {0}, 1, 100, torch::kCPU);
  // Step 1: both name cue 0 (ages 1, 2). Step 2: slot 0 leaves, slot 1 reaches its lifespan.
  // Step 3: new agents take both slots (their actions are ignored). Step 4: they act.
  const std::vector<std::vector<int64_t>> actions = {{0, 0}, {kLeave, 0}, {kLeave, kLeave}, {0, 0}};
  std::vector<torch::Tensor> obs_after;
  for (const auto& a : actions) {
    replay.begin_step(env);
    auto t = torch::tensor(a, torch::kInt64).view({1, 2});
    policy::write_actions(env, 0, t);
    env.step();
    replay.end_step(env, {t});
    obs_after.push_back(policy::obs_tensor(env, 0, torch::kCPU).clone());
  }
  const auto slots = torch::tensor({0, 1, 2, 3}), envs = torch::zeros({4}, torch::kInt64);
  const double gamma = 0.5;
  const auto boot = replay.gather(slots, envs, 1, gamma, TransitionReplay::Truncation::kBootstrap).groups[0];
  const auto term = replay.gather(slots, envs, 1, gamma, TransitionReplay::Truncation::kAsTermination).groups[0];
  const auto active = boot.active;
  EXPECT_TRUE(torch::equal(active, torch::tensor({1.0f, 1.0f, 1.0f, 1.0f, 0.0f, 0.0f, 1.0f, 1.0f}).view({4, 2})))
      << active;
  // Step 2: slot 0 left (no bootstrap), slot 1's own truncation bootstraps from its final
  // observation (age 3 of 3).
  EXPECT_FLOAT_EQ(boot.discounts[1][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(boot.discounts[1][1].item<float>(), 0.5f);
  EXPECT_TRUE(torch::equal(boot.next_obs[1][1], obs_after[1][0][1]));
  EXPECT_FLOAT_EQ(boot.next_obs[1][1][2].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(term.discounts[1][1].item<float>(), 0.0f) << "time_limit_bootstrap = false";
  // Agents that go on bootstrap under both readings.
  EXPECT_FLOAT_EQ(boot.discounts[0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(term.discounts[0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(term.discounts[3][1].item<float>(), 0.5f);
}

}  // namespace
}  // namespace covey::rl
