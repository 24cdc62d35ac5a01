// A categorical distributional critic's pieces (C51, Bellemare et al. 2017; D4PG, Barth-Maron et
// al. 2018), each a pure function of its tensors.
//
// The value distribution lives on K atoms z_j = v_min + j * dz, dz = (v_max - v_min) / (K - 1),
// with probabilities p_j = softmax(logits)_j; its mean is sum_j p_j z_j. A target distribution
// is projected back onto the atoms: each atom z_j of the next state's distribution moves to
// Tz_j = clamp(G + d * z_j, v_min, v_max) (G the n-step return, d its discount, 0 after a
// termination) and its probability splits between the two atoms around it, in proportion to
// closeness (all of it to one atom when Tz_j falls on it).
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace covey::rl {

// The atoms, [K] float32 on `like`'s device. K >= 2 and v_min < v_max.
torch::Tensor atom_support(double v_min, double v_max, int64_t atoms, const torch::Tensor& like);

// next_probs [..., K], returns and discounts [...] -> the projected target probabilities [..., K].
torch::Tensor categorical_projection(const torch::Tensor& next_probs, const torch::Tensor& returns,
                                     const torch::Tensor& discounts, double v_min, double v_max);

// The mean of the distribution with these logits [..., K] on `support` [K], [...].
torch::Tensor distribution_mean(const torch::Tensor& logits, const torch::Tensor& support);

}  // namespace covey::rl
