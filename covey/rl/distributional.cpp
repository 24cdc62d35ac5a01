#include "covey/rl/distributional.h"

#include <stdexcept>

namespace covey::rl {

torch::Tensor atom_support(double v_min, double v_max, int64_t atoms, const torch::Tensor& like) {
  if (atoms < 2 || !(v_min < v_max)) throw std::invalid_argument("atom_support: need 2 or more atoms and v_min < v_max");
  return torch::linspace(v_min, v_max, atoms, torch::TensorOptions().dtype(torch::kFloat32).device(like.device()));
}

torch::Tensor categorical_projection(const torch::Tensor& next_probs, const torch::Tensor& returns,
                                     const torch::Tensor& discounts, double v_min, double v_max) {
  const int64_t k = next_probs.size(-1);
  const double dz = (v_max - v_min) / static_cast<double>(k - 1);
  auto z = atom_support(v_min, v_max, k, next_probs).to(next_probs.dtype());
  auto moved = (returns.unsqueeze(-1) + discounts.unsqueeze(-1) * z).clamp(v_min, v_max);  // [..., K]
  auto b = (moved - v_min) / dz;
  auto lower = b.floor().clamp(0, k - 1), upper = b.ceil().clamp(0, k - 1);
  // Where b is whole, lower == upper and the whole probability goes there.
  auto to_lower = next_probs * (upper - b + (lower == upper).to(b.dtype()));
  auto to_upper = next_probs * (b - lower);
  auto flat = next_probs.reshape({-1, k});
  auto out = torch::zeros_like(flat);
  out.scatter_add_(1, lower.reshape({-1, k}).to(torch::kInt64), to_lower.reshape({-1, k}));
  out.scatter_add_(1, upper.reshape({-1, k}).to(torch::kInt64), to_upper.reshape({-1, k}));
  return out.reshape(next_probs.sizes());
}

torch::Tensor distribution_mean(const torch::Tensor& logits, const torch::Tensor& support) {
  return (torch::softmax(logits, -1) * support).sum(-1);
}

}  // namespace covey::rl
