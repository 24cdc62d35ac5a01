// The networked team (covey/algos/networked trains it): the stacked per-agent networks, the graph
// they exchange over and the channels that carry what they exchange, with the acting state of B
// envs. The learner (covey/algos/networked/learner.cpp) collects with forward() and replays a
// rollout from the states it recorded; the evaluation and deployment forms (team_policy) act
// greedily with it, and networked_policy_loader() reads a team back from a checkpoint.
//
// One step of the team, forward():
//  1. received fingerprints (the neighbours' last policies) and messages (from the last hidden
//     states) cross their channels, each draw recorded in the TeamStep so that an update can
//     replay them;
//  2. each agent's LSTM reads its observation and what it received (zero state at an episode's
//     start), its policy gives the probabilities, sampled (training) or argmax (greedy);
//  3. the actions, one-hot, cross the critics' channel; each critic values its hidden state with
//     its neighbours' actions.
// advance() then moves the acting state on after the env stepped, restarting the channels of the
// envs whose episode ended (seeded by that episode, so a replay of it draws the same noise).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <torch/torch.h>

#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/nn/tensor_channel.h"
#include "covey/policy/actor.h"
#include "covey/policy/loader.h"
#include "covey/policy/networked_model.h"

namespace covey::policy {

inline constexpr uint64_t kChannelStream = 0x6e65742d636f6d6dULL;  // "net-comm"

// The graph the agents exchange over: the env's comm topology, or CACC's chain of comm_hops when
// the env shares no observations.
comm::Topology make_topology(const ParamValues& env, int agents);

inline comm::ChannelConfig clean_channel() { return comm::ChannelConfig{}; }

// Acting state of a team over B envs.
struct ActingState {
  torch::Tensor h, c, h_msg;   // [B, A, H]; h_msg: the last hidden state, before episode resets
  torch::Tensor fingerprint;   // [B, A, n_a]: the policy of the previous step (uniform at a start)
  torch::Tensor start;         // [B, 1, 1]: 1 where the coming step starts an episode
  std::unique_ptr<nn::TensorChannel> messages, fingerprints, actions;
};

// One forward of the team at the current observation, and what it needs to be replayed.
struct TeamStep {
  // The state it started from (the first step of a rollout replays from here).
  torch::Tensor h0, c0, h_msg0, start;
  std::optional<nn::ChannelState> messages0;
  torch::Tensor obs, fp_received, own_fp, actions_received, probs, actions, value, h, c;
  nn::ChannelDraw message_draw;
};

// A team's networks, its graph and its channels: everything that acts. The learner trains its
// model; evaluation and deployment act with it (team_policy).
class NetworkedTeam {
 public:
  NetworkedTeam(NetworkedModel model, comm::Topology topology, comm::ChannelConfig channel,
                comm::ChannelConfig critic_channel, torch::Device device)
      : model_(std::move(model)),
        topology_(std::move(topology)),
        channel_(channel),
        critic_channel_(critic_channel),
        device_(device) {}

  NetworkedModel& model() { return model_; }
  const NetworkedModel& model() const { return model_; }
  const comm::Topology& topology() const { return topology_; }
  const comm::ChannelConfig& channel() const { return channel_; }

  // Zero LSTM state, uniform fingerprints, fresh channels, for B = envs envs.
  ActingState initial_state(int64_t envs) const;
  // Env `env`'s channels restart from the seed of its episode.
  void restart_channels(ActingState& s, int64_t env, uint64_t episode_seed) const;

  // greedy: argmax; else sampled with torch's generator (training).
  TeamStep forward(ActingState& s, const torch::Tensor& obs, bool greedy);

  // After the env stepped with t.actions: ended [B] (uint8, CPU), episode_seed(k) the seed of env
  // k's next episode.
  template <typename SeedOf>
  void advance(ActingState& s, const TeamStep& t, const torch::Tensor& ended, SeedOf episode_seed) const {
    auto e = ended.to(torch::kFloat32).to(device_).view({-1, 1, 1});
    s.h = t.h;
    s.c = t.c;
    s.h_msg = t.h;
    const double uniform = 1.0 / static_cast<double>(model_->options().actions);
    s.fingerprint = t.probs * (1.0 - e) + uniform * e;
    s.start = e;
    const uint8_t* flags = ended.data_ptr<uint8_t>();
    for (int64_t k = 0; k < ended.size(0); ++k) {
      if (flags[k]) restart_channels(s, k, episode_seed(k));
    }
  }

 private:
  NetworkedModel model_;
  comm::Topology topology_;
  comm::ChannelConfig channel_, critic_channel_;
  torch::Device device_;
};

// Epsilon the most-heard agent spends per step on what the team exchanges while acting (basic
// composition); infinite when the channel is not private, 0 when the team exchanges nothing.
double team_epsilon_per_step(const NetworkedTeam& team);

// Greedy (or sampled) acting in an evaluation, reporting team_epsilon_episode over a private
// channel; its team_actor() is the deployment form (networked_policy_loader() says how it seeds its channels).
std::shared_ptr<TeamPolicy> team_policy(std::shared_ptr<NetworkedTeam> team);

// Checkpoints: a policy.json "model" entry with a "networked" key is a networked team's; the loader
// reads its networks from the checkpoint's "model/<group>" archive and gives a TeamPolicy acting on
// envs made by the factory (whose comm_* parameters give the graph and the channel). Its
// team_actor(M, seed) is the deployment form: an env whose episode ended starts afresh (zero LSTM
// state, uniform fingerprints, its channels reseeded), env k's e-th episode seeding its channels
// from (seed, e * M + k), as `covey eval` over M envs with that seed does.
PolicyLoader networked_policy_loader();

}  // namespace covey::policy
