// PpoKernelSteps: the forward, losses and backward of one PPO minibatch step (ppo.cpp, step 4)
// written by hand, for one group's actor and critic: MLPs over sgemm (covey/nn/mlp_kernel.h) and
// the losses' gradients by hand (covey/rl/loss_kernels.h), no autograd. On the CPU at MAPPO's
// sizes this takes a minibatch step from some forty LibTorch operations and their autograd nodes
// to a few passes over the data (docs/results/performance.md). ppo.cpp clips the gradients and
// makes the Adam step as it does after autograd, so optimiser state and checkpoints are the same.
//
// Contract: supports(model) says whether a group's networks can take this path: feed-forward,
// one network for every agent (shared parameters), Discrete actions, float32 on the CPU. The
// minibatch tensors are ppo.cpp's rows, [n, 1, ...], contiguous. actor_forward() computes the
// clipped surrogate and the entropy from the actor's current parameters and returns their figures;
// actor_backward() then writes d(policy_loss - entropy_coef * entropy)/dtheta into every actor
// parameter's grad(), overwriting it. critic_forward() and critic_backward() do the same for
// value_coef * value_loss (returning value_loss). The results equal the LibTorch path's to float
// rounding (a test compares the gradients): runs are deterministic either way, but the two paths'
// runs are not bit-identical. The actor's and the critic's calls touch disjoint state, so they may
// run on two threads at once.
#pragma once

#include <vector>

#include <torch/torch.h>

#include "covey/nn/actor_critic.h"
#include "covey/nn/mlp_kernel.h"
#include "covey/rl/loss_kernels.h"

namespace covey::algos {

class PpoKernelSteps {
 public:
  static bool supports(nn::GroupActorCritic& model);
  explicit PpoKernelSteps(nn::GroupActorCritic& model);

  rl::SurrogateFigures actor_forward(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                     const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                                     const torch::Tensor& advantages, const torch::Tensor& active, double clip,
                                     double entropy_coef);
  void actor_backward() { actor_.backward(grad_logits_.data()); }

  double critic_forward(const torch::Tensor& critic_in, const torch::Tensor& old_values, const torch::Tensor& targets,
                        const torch::Tensor& active, double value_clip, double huber_delta, double value_coef);
  void critic_backward() { critic_.backward(grad_values_.data()); }

 private:
  nn::MlpKernel actor_, critic_;
  // Each forward's inputs, kept alive until its backward has read them.
  torch::Tensor actor_in_, critic_in_;
  std::vector<float> grad_logits_, grad_values_;
};

}  // namespace covey::algos
