// TensorChannel: covey/comm/channel.h's channel for tensors, so messages a network computes keep
// their gradients on the way: clip, noise, k-step delay and loss, per ordered link, with the same
// topology, configuration, link generators (comm::link_seed) and noise sampler as the float form.
//
// A round is split in two so an update can replay exactly what acting saw:
//   draw()      the round's randomness from the link generators (CPU): per env, receiver and slot
//               with a sender, d noise values for the copy sent now, then (drop > 0) one uniform
//               for losing the copy that arrives now: Channel::transmit's order of draws;
//   transmit()  sent [B, A, d] -> received [B, A, K, d] with that draw: every copy is
//               clip(sent[sender]) + noise; what arrives is the copy sent `delay` rounds earlier
//               in the same episode (zeros before the first arrival); a lost copy becomes the last
//               one received on the link (or zeros, drop_to_zeros). Differentiable in `sent`.
// A clean channel's draw is empty (transmit() then only gathers).
// Envs restart their episodes independently: restart(b, seed) reseeds env b's links from
// (seed, link) and empties them, as Channel::reset does.
// state()/set_state() hold what transmit() carries between rounds (the copies still in flight and
// the last copies received), so a replay starts where acting started; save()/load() also cover
// the generators and round counters.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/random.h"

namespace covey::nn {

struct ChannelDraw {
  torch::Tensor noise;    // [B, A, K, d]; undefined without noise
  torch::Tensor arrived;  // [B, A, K, 1] 1 where a copy sent `delay` rounds ago in this episode arrives
  torch::Tensor kept;     // [B, A, K, 1] 1 where it arrives and is not lost
  torch::Tensor restart;  // [B, 1, 1, 1] 1 where env b's episode starts this round
};

struct ChannelState {
  std::vector<torch::Tensor> in_flight;  // the last delay + 1 copies sent, oldest first, [B, A, K, d]
  torch::Tensor last;                    // [B, A, K, d]
};

class TensorChannel {
 public:
  TensorChannel(const comm::ChannelConfig& config, const comm::Topology& topology, int64_t batch,
                int64_t message_size, torch::Device device);

  void restart(int64_t env, uint64_t seed);
  ChannelDraw draw();
  torch::Tensor transmit(const torch::Tensor& sent, const ChannelDraw& draw);

  // [A, K, 1] float: 1 where slot k of receiver i has a sender.
  const torch::Tensor& slot_mask() const { return slot_mask_; }
  bool clean() const;  // no clip, noise, delay or loss: received = sent[sender]
  ChannelState state() const { return state_; }
  void set_state(const ChannelState& state) { state_ = state; }

  void save(torch::serialize::OutputArchive& archive, const std::string& prefix) const;
  void load(torch::serialize::InputArchive& archive, const std::string& prefix);

 private:
  comm::ChannelConfig config_;
  comm::Topology topology_;
  int64_t batch_, agents_, slots_, size_;
  double scale_;
  torch::Device device_;
  torch::Tensor sender_index_;  // [A * K] int64, empty slots point at agent 0 (masked out)
  torch::Tensor slot_mask_;
  std::vector<FastRandom> random_;  // [B * A * A], env-major, link = sender * A + receiver
  std::vector<int64_t> round_;      // per env: rounds since its episode started
  ChannelState state_;
};

}  // namespace covey::nn
