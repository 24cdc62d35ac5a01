// ActorCriticKernels: the forward, losses and backward of an on-policy gradient step written by
// hand, for one group's actor and critic: MLPs over sgemm (covey/rl/mlp_kernel.h) and the losses'
// gradients by hand (covey/rl/loss_kernels.h), no autograd. PPO's minibatch steps (ppo.cpp, step
// 4) and A2C's steps (a2c.cpp, steps 3 and 4) use it. On the CPU at MPE's sizes this takes a step
// from some forty LibTorch operations and their autograd nodes to a few passes over the data
// (docs/results/performance.md). The learners then clip the gradients and make the Adam step as
// after autograd (OnPolicyLearner::apply_gradients), so optimiser state and checkpoints are the
// same.
//
// Contract: supports(model) says whether a group's networks can take this path: feed-forward,
// one network for every agent (shared parameters), Discrete actions, no set encoder, float32 on
// the CPU. Inputs
// are rows in any leading shape ([n, 1, ...] or [T, B, A, ...]), dense, with one row per
// agent-step. An actor forward computes its loss and figures from the actor's current parameters;
// actor_backward() then writes d(policy_loss - entropy_coef * entropy)/dtheta into every actor
// parameter's grad(), overwriting it:
//   surrogate_forward       PPO's clipped surrogate (old_log_probs: the acting policy's);
//   policy_gradient_forward A2C's -mean(A log pi(a)) (the surrogate's policy_loss; no KL or clip
//                           figures).
// critic_values() runs the critic and returns its outputs (valid until its next call);
// value_loss() then takes the loss on those values (covey/rl/loss_kernels.h: value_loss_gradient)
// and critic_backward() writes d(value_coef * loss)/dtheta into the critic's grad(). The results
// equal LibTorch's to float rounding (a test compares the gradients): runs are deterministic
// either way, but the two paths' runs are not bit-identical. The actor's and the critic's calls
// touch disjoint state, so they may run on two threads at once.
#pragma once

#include <vector>

#include <torch/torch.h>

#include "covey/nn/actor_critic.h"
#include "covey/rl/mlp_kernel.h"
#include "covey/rl/loss_kernels.h"

namespace covey::algos {

class ActorCriticKernels {
 public:
  static bool supports(nn::GroupActorCritic& model);
  explicit ActorCriticKernels(nn::GroupActorCritic& model);

  rl::SurrogateFigures surrogate_forward(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                         const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                                         const torch::Tensor& advantages, const torch::Tensor& active, double clip,
                                         double entropy_coef);
  rl::SurrogateFigures policy_gradient_forward(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                               const torch::Tensor& actions, const torch::Tensor& advantages,
                                               const torch::Tensor& active, double entropy_coef);
  void actor_backward() { actor_.backward(grad_logits_.data()); }

  // The critic's outputs for critic_in's rows, as a [rows] tensor that views the kernel's buffer.
  torch::Tensor critic_values(const torch::Tensor& critic_in);
  double value_loss(const torch::Tensor& old_values, const torch::Tensor& targets, const torch::Tensor& active,
                    double value_clip, double huber_delta, double value_coef);
  void critic_backward() { critic_.backward(grad_values_.data()); }

 private:
  // The actor's forward on actor_in's rows and the batch of its loss (logits, actions, active).
  rl::CategoricalBatch actor_batch(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                   const torch::Tensor& actions, const torch::Tensor& advantages,
                                   const torch::Tensor& active);

  rl::MlpKernel actor_, critic_;
  int64_t critic_rows_ = 0;
  const float* values_ = nullptr;
  // The tensors a loss reads, kept alive until it has read them.
  torch::Tensor mask_, actions_, advantages_, active_;
  std::vector<float> grad_logits_, grad_values_;
};

}  // namespace covey::algos
