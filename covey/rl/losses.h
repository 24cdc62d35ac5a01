// The loss pieces every learner shares, each a pure function of its tensors (the gradient
// clippers excepted: they scale the gradients they are given, in place).
//
// Masks are 0/1 tensors of the data's shape: 1 where an agent-step counts (the agent was active).
// The per-entry functions (clipped_surrogate, value_error) return one value per entry, so that
// each family reduces them its own way: a masked mean over every row (the on-policy family), or a
// mean over time and envs per agent (the networked family, whose team loss sums its agents').
#pragma once

#include <vector>

#include <torch/torch.h>

namespace covey::rl {

// sum(x * mask) / max(sum(mask), 1): the mean over the entries that count (0 when none does).
torch::Tensor masked_mean(const torch::Tensor& x, const torch::Tensor& mask);

// The epsilon of standardize_advantages (MAPPO's r_mappo.py: (A - mean) / (std + 1e-5)).
inline constexpr double kAdvantageStdEpsilon = 1e-5;

// (A - mean) / (std + 1e-5), mean and (unbiased) std over the entries where mask is nonzero; the
// inactive entries are shifted and scaled alike (they count nowhere). With fewer than two entries
// that count, A is returned unchanged (its std is undefined). An undefined mask counts every entry.
torch::Tensor standardize_advantages(const torch::Tensor& advantages, const torch::Tensor& mask = {});

// PPO's clipped surrogate per entry (Schulman et al. 2017): min(rho A, clip(rho, 1 - clip,
// 1 + clip) A), with rho = exp(log_probs - old_log_probs). The policy loss is minus its mean.
torch::Tensor clipped_surrogate(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                const torch::Tensor& advantages, double clip);

// e^2 / 2 where |e| <= delta, delta (|e| - delta / 2) beyond; delta <= 0 gives e^2 / 2 everywhere.
torch::Tensor huber_or_square(const torch::Tensor& error, double delta);

// The value loss per entry: huber(targets - values), or with value_clip >= 0 (MAPPO's
// use_clipped_value_loss) max(huber(targets - values), huber(targets - V_clipped)) with
// V_clipped = old_values + clip(values - old_values, -value_clip, value_clip); a negative
// value_clip (kNoValueClip) leaves the values unclipped.
inline constexpr double kNoValueClip = -1.0;
torch::Tensor value_error(const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& targets,
                          double value_clip, double huber_delta);

// Scales the gradients of params so that their global L2 norm is at most max_norm (torch's
// clip_grad_norm_: by max_norm / (norm + 1e-6) when that is below 1); max_norm <= 0 leaves them.
// Returns the norm before clipping. Parameters without a gradient are skipped.
double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm);

// The same for parameters stacked over `rows` agents (every parameter's leading dimension is the
// agent): per_row clips each agent's norm on its own (one optimiser per agent), otherwise the
// norm of the whole stack. Returns the largest norm before clipping.
double clip_stacked_grad_norm(const std::vector<torch::Tensor>& params, int64_t rows, double max_norm, bool per_row);

}  // namespace covey::rl
