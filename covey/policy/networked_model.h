// NetworkedModel: the per-agent LSTM actor-critics of deeprl_network (Chu et al., ICLR 2020;
// agents/policies.py and agents/models.py), one copy per agent, every copy evaluated in one
// batched matmul (covey/nn/mlp.h StackedLinear, covey/nn/lstm.h StackedLstm).
//
// Per agent i with neighbour slots k = 1..K (from the topology; empty slots are zero and masked):
//   net_ia2c     s = ReLU(W_ob x_i)                                    -> LSTM -> heads
//   net_ia2c_fp  s = [ReLU(W_ob x_i), ReLU(W_fp [fp_k])]                -> LSTM
//   consensusnet s = ReLU(W_ob x_i)                                    -> LSTM (averaged over
//                neighbours after every update by the learner)
//   neurcomm     s = [ReLU(W_ob x_i), ReLU(W_fp [fp_k]), ReLU(W_msg [h_k(t-1)])] -> LSTM
//   commnet      s = tanh(W_ob x_i + b) + W_msg mean_k h_k(t-1) + b_msg           -> LSTM
//   dial         s = ReLU(W_ob x_i) + ReLU(W_msg [m_k]) + onehot(argmax fp_i, 64) -> LSTM, where
//                the message each agent sends is m = ReLU(W_out h(t-1)); with own_action_input =
//                false the one-hot term is left out (a covey departure)
// x_i is what the env gives agent i (with comm_topology = chain, its own 5-tuple plus its
// neighbours' through the env's channel: the reference's neighbourhood observation); fp_k are
// the neighbours' policies of the previous step (fingerprints) and h_k(t-1) their previous hidden
// states, both as received through the learner's channel.
// Heads: actor logits = W_pi h (softmax policy); critic V = W_v [h, onehot(a_k) for every slot],
// the neighbours' current actions as received.
// Every weight is orthogonal with gain sqrt(2), biases zero (the reference's ortho_init).
// Tensors are [B, A, ...] (envs, agents) at the interface; copies layout inside.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "covey/nn/lstm.h"
#include "covey/nn/mlp.h"
#include "covey/policy/networked_options.h"

namespace covey::policy {

class NetworkedModelImpl : public torch::nn::Module {
 public:
  explicit NetworkedModelImpl(const NetworkedModelOptions& options);
  const NetworkedModelOptions& options() const { return options_; }

  bool uses_fingerprints() const;      // neighbours' previous policies (net_ia2c_fp, neurcomm)
  bool uses_own_fingerprint() const;   // dial, unless own_action_input is off
  bool uses_messages() const;          // neurcomm, commnet, dial
  int64_t message_size() const;        // what one agent sends per step

  // What every agent sends from its previous hidden state h [B, A, H]: h itself (neurcomm,
  // commnet) or ReLU(W_out h) (dial).
  torch::Tensor message(const torch::Tensor& h_prev);
  // One step of every agent's LSTM. fingerprints [B, A, K, n_a] (received), own_fingerprint
  // [B, A, n_a], messages [B, A, K, m] (received), slot_mask [A, K, 1]; unused ones may be
  // undefined. Returns {h', c'}.
  std::pair<torch::Tensor, torch::Tensor> core(const torch::Tensor& obs, const torch::Tensor& fingerprints,
                                               const torch::Tensor& own_fingerprint, const torch::Tensor& messages,
                                               const torch::Tensor& slot_mask, const torch::Tensor& h,
                                               const torch::Tensor& c);
  torch::Tensor logits(const torch::Tensor& h);  // [B, A, n_a]
  // neighbour_actions [B, A, K, n_a] (received one-hots) -> [B, A]
  torch::Tensor value(const torch::Tensor& h, const torch::Tensor& neighbour_actions);

  std::vector<torch::Tensor> lstm_parameters() const { return lstm_->lstm_parameters(); }

 private:
  NetworkedModelOptions options_;
  nn::StackedLinear obs_fc_{nullptr}, fp_fc_{nullptr}, msg_fc_{nullptr}, msg_out_{nullptr};
  nn::StackedLstm lstm_{nullptr};
  nn::StackedLinear actor_{nullptr}, critic_{nullptr};
};
TORCH_MODULE(NetworkedModel);

}  // namespace covey::policy
