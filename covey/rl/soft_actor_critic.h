// The pieces of soft actor-critics (SAC, Haarnoja et al. 2018; MASAC), each a pure function of its
// tensors; draws use torch's default generator.
//
// A Box policy is a tanh-squashed Gaussian: u = mean + exp(log_std) * eps (eps ~ N(0, 1), the
// reparameterisation, so the action is differentiable in mean and log_std), mapped onto the Box
// as a = low + (high - low) (tanh(u) + 1) / 2, with
//   log pi(a) = sum_d [ log N(u_d; mean_d, std_d) - log(1 - tanh(u_d)^2 + 1e-6) - log((high_d - low_d) / 2) ].
// A Discrete policy's sample is the straight-through Gumbel-softmax one-hot y
// (covey/rl/deterministic_policy.h), with log pi(y) = sum_a y_a log_softmax(logits)_a.
#pragma once

#include <cstdint>

#include <torch/torch.h>

#include "covey/rl/deterministic_policy.h"

namespace covey::rl {

struct PolicySample {
  torch::Tensor action;    // [..., d]: the Box action, or the one-hot
  torch::Tensor log_prob;  // [...]
};

// log_std is clamped to [-20, 2] (SAC's LOG_STD_MIN and LOG_STD_MAX) before use.
PolicySample tanh_gaussian_sample(const torch::Tensor& mean, const torch::Tensor& log_std, const BoxBounds& box);
PolicySample gumbel_softmax_sample(const torch::Tensor& logits);

// The temperature's loss, -mean over active of log_alpha * (log_prob + target_entropy) with the
// bracket detached: its gradient raises alpha while the policy's entropy (-log_prob) is below the
// target, and lowers it above.
torch::Tensor temperature_loss(const torch::Tensor& log_alpha, const torch::Tensor& log_prob,
                               const torch::Tensor& active, double target_entropy);

// MASAC's target entropies (marlbenchmark/off-policy): 0.5 log n for a Discrete(n) group, -d for
// a Box of d dimensions.
double target_entropy(bool discrete, int64_t width);

}  // namespace covey::rl
