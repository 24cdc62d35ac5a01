// The on-policy losses with their gradients written by hand, over plain float arrays: the CPU
// fast path of PPO's and A2C's steps (covey/algos/actor_critic_kernels.h), where the thirty-odd
// small LibTorch operations and autograd nodes of these losses cost more than their arithmetic.
//
// Contract: each function computes the same loss as its LibTorch counterpart in
// covey/algos/ppo.cpp or a2c.cpp, to float rounding (per-row values in float, sums in double), and writes
// dLoss/d(its input) for every row, exactly as autograd would give it: where min, max or clamp
// meet a tie, the gradient is split or passed as LibTorch's derivatives do (min/max: half to each
// side; clamp: passed at the bounds). Rows are weighted by `active` (0/1) and means divide by
// max(sum(active), 1), as rl::masked_mean does.
#pragma once

#include <cstdint>

namespace covey::rl {

// A minibatch of a categorical policy's rows: logits [rows, choices], a mask [rows, choices] of
// allowed choices (nullptr: all allowed; a disallowed logit counts as -1e10, as
// ActionDistribution::categorical fills it), the actions taken [rows], their log-probabilities
// under the acting policy [rows] (the surrogate only), advantages [rows] and active [rows].
struct CategoricalBatch {
  const float* logits = nullptr;
  const bool* mask = nullptr;
  const int64_t* actions = nullptr;
  const float* old_log_probs = nullptr;
  const float* advantages = nullptr;
  const float* active = nullptr;
  int64_t rows = 0, choices = 0;
};

// What the surrogate step reports (ppo.cpp's statistics): the clipped-surrogate loss, the mean
// entropy, the k3 estimate of KL(old || new), and the fraction of rows whose ratio left the clip
// range, each a masked mean.
struct SurrogateFigures {
  double policy_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

// L = -masked_mean(min(rho A, clip(rho, 1 - clip, 1 + clip) A)) - entropy_coef masked_mean(H),
// rho = exp(log pi(a) - old_log_prob); writes dL/dlogits into grad_logits [rows, choices] (0 at
// disallowed choices).
SurrogateFigures clipped_surrogate_gradient(const CategoricalBatch& batch, double clip, double entropy_coef,
                                            float* grad_logits);

// A2C's L = -masked_mean(A log pi(a)) - entropy_coef masked_mean(H); writes dL/dlogits as above.
// Its figures are policy_loss and entropy (approx_kl and clip_fraction stay 0).
SurrogateFigures policy_gradient_gradient(const CategoricalBatch& batch, double entropy_coef, float* grad_logits);

// L = masked_mean(max(huber(R - V), huber(R - V_clipped))), V_clipped = V_old + clamp(V - V_old,
// -value_clip, value_clip) (value_clip < 0: the first term only; huber_delta <= 0: 0.5 e^2).
// Returns L and writes d(coef L)/dvalues into grad_values [rows].
double value_loss_gradient(const float* values, const float* old_values, const float* targets, const float* active,
                           int64_t rows, double value_clip, double huber_delta, double coef, float* grad_values);

}  // namespace covey::rl
