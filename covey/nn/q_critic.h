// QCritic: the action-value critics of the MADDPG family (MADDPG, DDPG, MATD3, MASAC),
// one or two heads (TD3's twin critics are two independent networks, not two outputs of one).
//
// forward(x [M, A, in]) -> [M, A, heads]: row x[m, i] is agent i's critic input (what it sees
// and the actions it is conditioned on, assembled by the learner). A distributional critic
// (out = atoms) gives its logits per head through outputs(), [M, A, heads, out]. With share_parameters one
// network serves every agent of the group (the learner appends the agent's one-hot to tell them
// apart); otherwise each agent has its own copy, evaluated in one batched matmul (covey/nn/mlp.h).
// Hidden layers as Mlp's (orthogonal, gain sqrt(2) for ReLU), the output layer with gain 1.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "covey/nn/mlp.h"

namespace covey::nn {

struct QCriticOptions {
  int64_t num_agents = 1;
  int64_t in = 1;
  int64_t hidden = 64;
  int64_t layers = 2;
  Activation activation = Activation::kRelu;
  bool input_layer_norm = false;
  bool share_parameters = true;
  int64_t heads = 1;  // 2: twin critics
  int64_t out = 1;    // outputs per head: 1 (a value), or a distributional critic's atoms (D4PG)
};

class QCriticImpl : public torch::nn::Module {
 public:
  explicit QCriticImpl(const QCriticOptions& options);
  const QCriticOptions& options() const { return options_; }
  torch::Tensor forward(const torch::Tensor& x);  // [M, A, in] -> [M, A, heads] (out = 1)
  torch::Tensor outputs(const torch::Tensor& x);  // [M, A, in] -> [M, A, heads, out]

 private:
  QCriticOptions options_;
  std::vector<Mlp> heads_;
};
TORCH_MODULE(QCritic);

}  // namespace covey::nn
