// The replay buffer (covey/rl/replay.h): n-step returns and discounts against a hand computation
// from the rewards the envs gave, termination (no bootstrap) kept apart from truncation (bootstrap
// from the final observation), the ring's overwrite, the reward moments, and the checkpoint round
// trip, and whole episodes for recurrent learners.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/policy/acting.h"
#include "covey/rl/replay.h"

namespace covey::rl {
namespace {

// Steps `env` `steps` times with actions k mod n, storing every step; returns, per step, the
// rewards [B, A], the episode ends [B] and the observations the next step bootstraps from.
struct Recorded {
  std::vector<torch::Tensor> rewards, ended, next_obs;
};

Recorded fill(VectorEnv& env, TransitionReplay& replay, int steps) {
  Recorded r;
  const auto& g = env.spec().groups[0];
  for (int t = 0; t < steps; ++t) {
    replay.begin_step(env);
    auto actions = torch::full({env.num_envs(), g.num_agents()}, (t * 7 + 3) % g.action_space.n(), torch::kInt64);
    policy::write_actions(env, 0, actions);
    env.step();
    replay.end_step(env, {actions});
    auto ended = policy::episode_ended_tensor(env).to(torch::kFloat32).clone();
    r.rewards.push_back(policy::reward_tensor(env, 0).to(torch::kFloat32).clone());
    r.ended.push_back(ended);
    r.next_obs.push_back(torch::where(ended.gt(0).view({-1, 1, 1}), policy::final_obs_tensor(env, 0, torch::kCPU),
                                      policy::obs_tensor(env, 0, torch::kCPU))
                             .clone());
  }
  return r;
}

TEST(Replay, NStepReturnsStopAtTheEpisodesEndAndTruncationBootstraps) {
  // simple_spread truncates every 3 steps; 7 vector steps of 2 envs.
  const EnvFactory factory("mpe/simple_spread", {{"N", "2"}, {"max_cycles", "3"}});
  VectorEnv env(factory, 2, 5);
  TransitionReplay replay(factory.spec(), {0}, 2, 100, torch::kCPU);
  const Recorded rec = fill(env, replay, 7);
  ASSERT_EQ(replay.size(), 14);
  const double gamma = 0.9;
  const int64_t n = 3;
  std::vector<int64_t> slots, envs;
  for (int64_t t = 0; t < 7; ++t) {
    for (int64_t b = 0; b < 2; ++b) {
      slots.push_back(t);
      envs.push_back(b);
    }
  }
  const ReplayBatch batch = replay.gather(torch::tensor(slots), torch::tensor(envs), n, gamma);
  const auto& g = batch.groups[0];
  for (size_t i = 0; i < slots.size(); ++i) {
    const int64_t t = slots[i], b = envs[i];
    // The window: at most n steps, ending with the step that ended the episode or the newest (6).
    int64_t m = 1;
    while (m < n && t + m <= 6 && rec.ended[t + m - 1][b].item<float>() == 0) ++m;
    for (int64_t a = 0; a < 2; ++a) {
      double expected = 0, weight = 0, team = 0;
      for (int64_t k = 0; k < m; ++k) {
        expected += std::pow(gamma, k) * rec.rewards[t + k][b][a].item<double>();
        weight += std::pow(gamma, k);
        team += std::pow(gamma, k) * rec.rewards[t + k][b].sum().item<double>();
      }
      EXPECT_NEAR(g.returns[i][a].item<double>(), expected, 1e-5) << "t " << t << " env " << b;
      EXPECT_NEAR(g.weights[i][a].item<double>(), weight, 1e-6);
      // MPE only truncates: every target bootstraps, from the final observation at an episode's end.
      EXPECT_NEAR(g.discounts[i][a].item<double>(), std::pow(gamma, m), 1e-6);
      EXPECT_NEAR(batch.team_returns[i].item<double>(), team, 1e-4);
    }
    EXPECT_TRUE(torch::equal(g.next_obs[i], rec.next_obs[t + m - 1][b])) << "t " << t << " env " << b;
    EXPECT_NEAR(batch.team_discounts[i].item<double>(), std::pow(gamma, m), 1e-6);
  }
  // Valued as terminations (EPyMARL's runner), the windows that reach their episode's end stop
  // bootstrapping; the others, and every return, stay as they are.
  const ReplayBatch as_end = replay.gather(torch::tensor(slots), torch::tensor(envs), n, gamma,
                                           TransitionReplay::Truncation::kAsTermination);
  for (size_t i = 0; i < slots.size(); ++i) {
    const int64_t t = slots[i], b = envs[i];
    int64_t m = 1;
    while (m < n && t + m <= 6 && rec.ended[t + m - 1][b].item<float>() == 0) ++m;
    const bool reaches_end = rec.ended[t + m - 1][b].item<float>() != 0;
    const double expected = reaches_end ? 0.0 : std::pow(gamma, m);
    EXPECT_NEAR(as_end.groups[0].discounts[i][0].item<double>(), expected, 1e-6) << "t " << t << " env " << b;
    EXPECT_NEAR(as_end.team_discounts[i].item<double>(), expected, 1e-6);
    EXPECT_TRUE(torch::equal(as_end.groups[0].returns[i], g.returns[i]));
  }
}

TEST(Replay, TerminationStopsTheBootstrap) {
  // The two-step game: actions (1, 1) lead to 2B and pay 8 at step 2, which terminates.
  const EnvFactory factory("toy/two_step", {});
  VectorEnv env(factory, 1, 0);
  TransitionReplay replay(factory.spec(), {0}, 1, 10, torch::kCPU);
  for (int t = 0; t < 2; ++t) {
    replay.begin_step(env);
    auto actions = torch::ones({1, 2}, torch::kInt64);
    policy::write_actions(env, 0, actions);
    env.step();
    replay.end_step(env, {actions});
  }
  const auto one = replay.gather(torch::tensor({0, 1}), torch::tensor({0, 0}), 1, 0.5);
  EXPECT_FLOAT_EQ(one.groups[0].returns[0][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(one.groups[0].discounts[0][0].item<float>(), 0.5f);  // step 1 goes on
  EXPECT_FLOAT_EQ(one.groups[0].returns[1][1].item<float>(), 8.0f);
  EXPECT_FLOAT_EQ(one.groups[0].discounts[1][1].item<float>(), 0.0f);  // terminated
  EXPECT_FLOAT_EQ(one.team_returns[1].item<float>(), 16.0f);
  EXPECT_FLOAT_EQ(one.team_discounts[1].item<float>(), 0.0f);
  const auto two = replay.gather(torch::tensor({0}), torch::tensor({0}), 2, 0.5);
  EXPECT_FLOAT_EQ(two.groups[0].returns[0][0].item<float>(), 4.0f);  // 0 + 0.5 * 8
  EXPECT_FLOAT_EQ(two.groups[0].weights[0][0].item<float>(), 1.5f);
  EXPECT_FLOAT_EQ(two.groups[0].discounts[0][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(two.team_returns[0].item<float>(), 8.0f);
  // The stored actions and observations are the ones taken and seen.
  EXPECT_EQ(two.groups[0].actions[0][0].item<int64_t>(), 1);
  EXPECT_FLOAT_EQ(two.groups[0].obs[0][0][0].item<float>(), 1.0f);  // state 0's one-hot
}

TEST(Replay, EpisodesStartAtAnEpisodesFirstStepAndAreValidUntilItsEnd) {
  // simple_spread truncates every 3 steps: episodes start at steps 0, 3 and 6 of both envs; fill's
  // actions (7t + 3) mod 5 are 3, 0, 2 | 4, 1, 3 | 0, so each start has its own first action.
  const EnvFactory factory("mpe/simple_spread", {{"N", "2"}, {"max_cycles", "3"}});
  VectorEnv env(factory, 2, 5);
  TransitionReplay replay(factory.spec(), {0}, 2, 100, torch::kCPU);
  const Recorded rec = fill(env, replay, 7);
  torch::manual_seed(1);
  const EpisodeBatch batch = replay.sample_episodes(200, 3);
  const auto& g = batch.groups[0];
  ASSERT_EQ(g.obs.sizes(), (std::vector<int64_t>{3, 200, 2, factory.spec().groups[0].obs_size()}));
  std::map<int64_t, int64_t> starts = {{3, 0}, {4, 3}, {0, 6}};  // first action -> first step
  std::set<int64_t> seen;
  for (int64_t i = 0; i < 200; ++i) {
    const int64_t first = g.actions[0][i][0].item<int64_t>();
    ASSERT_TRUE(starts.count(first)) << "episode " << i << " starts with action " << first;
    const int64_t t0 = starts[first];
    seen.insert(t0);
    const int64_t stored = std::min<int64_t>(3, 7 - t0);  // the last episode has one stored step
    for (int64_t k = 0; k < 3; ++k) {
      EXPECT_EQ(batch.valid[k][i].item<float>(), k < stored ? 1.0f : 0.0f) << "episode " << i << " step " << k;
      if (k >= stored) continue;
      EXPECT_EQ(g.actions[k][i][0].item<int64_t>(), (7 * (t0 + k) + 3) % 5);
      // Which env it came from is not known here; both envs step alike but for their seeds, so
      // the step's next observation is one of theirs.
      const bool env0 = torch::equal(g.next_obs[k][i], rec.next_obs[t0 + k][0]);
      const bool env1 = torch::equal(g.next_obs[k][i], rec.next_obs[t0 + k][1]);
      EXPECT_TRUE(env0 || env1);
      if (k + 1 < stored) {
        EXPECT_TRUE(torch::equal(g.next_obs[k][i], g.obs[k + 1][i]));
      }
      EXPECT_EQ(batch.ended[k][i].item<float>(), k == 2 ? 1.0f : 0.0f);
    }
  }
  EXPECT_EQ(seen, (std::set<int64_t>{0, 3, 6}));
  // A ring that has wrapped: 4 slots hold steps 4, 5, 6 and 3. Step 3 is the oldest (what came
  // before it is overwritten), so only step 6 counts as a start.
  VectorEnv env2(factory, 2, 5);
  TransitionReplay ring(factory.spec(), {0}, 2, 8, torch::kCPU);
  EXPECT_THROW(ring.sample_episodes(1, 3), InputError);
  fill(env2, ring, 7);
  const EpisodeBatch wrapped = ring.sample_episodes(50, 3);
  EXPECT_TRUE(wrapped.groups[0].actions[0].eq(0).all().item<bool>());
  EXPECT_TRUE(torch::equal(wrapped.valid.sum(0), torch::ones({50})));
}

TEST(Replay, TheRingOverwritesTheOldestStepAndSamplesOnlyStoredOnes) {
  const EnvFactory factory("toy/bandit", {{"arms", "4"}});
  VectorEnv env(factory, 1, 0);
  TransitionReplay replay(factory.spec(), {0}, 1, 3, torch::kCPU);
  EXPECT_THROW(replay.sample(4, 1, 0.9), InputError);
  // fill's actions are (7t + 3) mod 4 with t counted per call: 3, then 3, 2, 1; arm 1 pays 1.
  fill(env, replay, 1);
  torch::manual_seed(0);
  auto first = replay.sample(50, 1, 0.9);
  EXPECT_TRUE(first.groups[0].actions.eq(3).all().item<bool>());  // only slot 0 is stored
  fill(env, replay, 3);
  EXPECT_EQ(replay.size(), 3);
  EXPECT_EQ(replay.capacity(), 3);
  const auto all = replay.gather(torch::tensor({0, 1, 2}), torch::tensor({0, 0, 0}), 1, 0.9);
  // The fourth step (action 1, paying 1) overwrote slot 0.
  EXPECT_EQ(all.groups[0].actions[0][0].item<int64_t>(), 1);
  EXPECT_EQ(all.groups[0].actions[1][0].item<int64_t>(), 3);
  EXPECT_EQ(all.groups[0].actions[2][0].item<int64_t>(), 2);
  EXPECT_FLOAT_EQ(all.groups[0].returns[0][0].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(all.groups[0].returns[1][0].item<float>(), 0.0f);
  // The reward moments count every stored reward, overwritten ones included: 0, 0, 1, 0.
  EXPECT_DOUBLE_EQ(replay.reward_moments(0).count, 4.0);
  EXPECT_DOUBLE_EQ(replay.reward_moments(0).mean, 0.25);
  EXPECT_NEAR(replay.reward_moments(0).stddev(), std::sqrt(0.1875), 1e-6);
}

TEST(Replay, CheckpointRoundTripRestoresEveryTransitionAndRefusesAnotherShape) {
  const EnvFactory factory("mpe/simple_spread", {{"N", "2"}, {"max_cycles", "4"}});
  VectorEnv env(factory, 3, 9);
  TransitionReplay replay(factory.spec(), {0}, 3, 12, torch::kCPU);
  fill(env, replay, 6);  // wraps the 4-slot ring
  std::stringstream bytes;
  {
    torch::serialize::OutputArchive archive;
    replay.save(archive);
    archive.save_to(bytes);
  }
  TransitionReplay restored(factory.spec(), {0}, 3, 12, torch::kCPU);
  {
    torch::serialize::InputArchive archive;
    archive.load_from(bytes);
    restored.load(archive);
  }
  EXPECT_EQ(restored.size(), replay.size());
  const auto slots = torch::tensor({0, 1, 2, 3, 3}), envs = torch::tensor({0, 1, 2, 0, 2});
  const auto a = replay.gather(slots, envs, 3, 0.95), b = restored.gather(slots, envs, 3, 0.95);
  EXPECT_TRUE(torch::equal(a.groups[0].obs, b.groups[0].obs));
  EXPECT_TRUE(torch::equal(a.groups[0].next_obs, b.groups[0].next_obs));
  EXPECT_TRUE(torch::equal(a.groups[0].returns, b.groups[0].returns));
  EXPECT_TRUE(torch::equal(a.groups[0].discounts, b.groups[0].discounts));
  EXPECT_TRUE(torch::equal(a.state, b.state));
  EXPECT_DOUBLE_EQ(restored.reward_moments(0).mean, replay.reward_moments(0).mean);
  EXPECT_DOUBLE_EQ(restored.team_reward_moments().m2, replay.team_reward_moments().m2);

  TransitionReplay other(factory.spec(), {0}, 3, 30, torch::kCPU);
  bytes.seekg(0);
  torch::serialize::InputArchive archive;
  archive.load_from(bytes);
  EXPECT_THROW(other.load(archive), InputError);
}

}  // namespace
}  // namespace covey::rl
