#include "covey/rl/losses.h"

#include <cmath>

namespace covey::rl {

torch::Tensor masked_mean(const torch::Tensor& x, const torch::Tensor& mask) {
  return (x * mask).sum() / mask.sum().clamp_min(1.0);
}

torch::Tensor standardize_advantages(const torch::Tensor& advantages, const torch::Tensor& mask) {
  auto selected = mask.defined() ? advantages.masked_select(mask.ne(0)) : advantages.reshape({-1});
  if (selected.numel() < 2) return advantages;
  return (advantages - selected.mean()) / (selected.std() + kAdvantageStdEpsilon);
}

torch::Tensor clipped_surrogate(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                const torch::Tensor& advantages, double clip) {
  auto ratio = torch::exp(log_probs - old_log_probs);
  return torch::min(ratio * advantages, torch::clamp(ratio, 1.0 - clip, 1.0 + clip) * advantages);
}

torch::Tensor huber_or_square(const torch::Tensor& error, double delta) {
  if (delta <= 0) return 0.5 * error * error;
  const auto abs = error.abs();
  return torch::where(abs <= delta, 0.5 * error * error, delta * (abs - 0.5 * delta));
}

torch::Tensor value_error(const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& targets,
                          double value_clip, double huber_delta) {
  auto error = huber_or_square(targets - values, huber_delta);
  if (value_clip < 0) return error;
  auto clipped = old_values + (values - old_values).clamp(-value_clip, value_clip);
  return torch::max(error, huber_or_square(targets - clipped, huber_delta));
}

double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm) {
  if (max_norm > 0) return torch::nn::utils::clip_grad_norm_(params, max_norm);
  double sum = 0;
  for (const auto& p : params) {
    if (p.grad().defined()) sum += p.grad().pow(2).sum().item<double>();
  }
  return std::sqrt(sum);
}

double clip_stacked_grad_norm(const std::vector<torch::Tensor>& params, int64_t rows, double max_norm, bool per_row) {
  torch::NoGradGuard no_grad;
  torch::Tensor sq;
  for (const auto& p : params) {
    if (!p.grad().defined()) continue;
    auto s = p.grad().reshape({rows, -1}).pow(2).sum(1);
    sq = sq.defined() ? sq + s : s;
  }
  if (!sq.defined()) return 0.0;
  auto norms = per_row ? sq.sqrt() : sq.sum().sqrt().expand({rows});
  if (max_norm > 0) {
    auto scale = (max_norm / (norms + 1e-6)).clamp_max(1.0);
    for (const auto& p : params) {
      if (!p.grad().defined()) continue;
      std::vector<int64_t> shape(static_cast<size_t>(p.dim()), 1);
      shape[0] = rows;
      p.grad().mul_(scale.reshape(shape));
    }
  }
  return norms.max().item<double>();
}

}  // namespace covey::rl
