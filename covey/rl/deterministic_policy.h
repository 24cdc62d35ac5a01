// The pieces the MADDPG family's deterministic policies share (MADDPG, DDPG, MATD3), each a pure function
// of its tensors. Random draws use torch's default generator, so a run's seed fixes them.
//
// Discrete groups act through the Gumbel-softmax (Jang et al. 2017; Maddison et al. 2017): the
// relaxed sample y = softmax((logits + g) / T), g = -log(-log U), made hard by the straight-through
// estimator: the forward value is the one-hot of argmax y, the gradient that of the soft y (EPyMARL's
// maddpg_controller, hard = True, T = 1). Box groups act with bounded means (the actor's tanh,
// covey/nn/actor_critic.h) and Gaussian noise.
#pragma once

#include <torch/torch.h>

#include "covey/core/spaces.h"

namespace covey::rl {

// Straight-through Gumbel-softmax over the last dimension: one-hot values [..., n] whose gradient
// with respect to logits is that of softmax((logits + g) / temperature).
torch::Tensor gumbel_softmax_hard(const torch::Tensor& logits, double temperature);

// The one-hot of the argmax, [..., n] float (MADDPG's target actions on Discrete groups).
torch::Tensor greedy_one_hot(const torch::Tensor& logits);

// A Box's bounds as tensors [d] on `like`'s device and dtype.
struct BoxBounds {
  torch::Tensor low, high;
  torch::Tensor half_range() const { return (high - low) * 0.5; }
};
BoxBounds box_bounds(const Space& space, const torch::Tensor& like);

// Exploration on a Box: mean + N(0, std^2) with std = std_fraction of half the Box's range per
// dimension, clipped to the bounds (DDPG's and MADDPG's Gaussian exploration).
torch::Tensor gaussian_exploration(const torch::Tensor& mean, const BoxBounds& box, double std_fraction);

// TD3's target policy smoothing (Fujimoto et al. 2018): mean + clip(N(0, std^2), -clip, clip),
// then clipped to the bounds; std and clip as fractions of half the Box's range.
torch::Tensor smoothed_target_actions(const torch::Tensor& mean, const BoxBounds& box, double std_fraction,
                                      double clip_fraction);

}  // namespace covey::rl
