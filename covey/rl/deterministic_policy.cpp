#include "covey/rl/deterministic_policy.h"

namespace covey::rl {

torch::Tensor gumbel_softmax_hard(const torch::Tensor& logits, double temperature) {
  // U in (0, 1): the clamp keeps log(-log U) finite at the float range's ends.
  auto u = torch::rand_like(logits).clamp(1e-10, 1.0 - 1e-7);
  auto soft = torch::softmax((logits - torch::log(-torch::log(u))) / temperature, -1);
  auto hard = torch::zeros_like(soft).scatter_(-1, soft.argmax(-1, true), 1.0);
  return hard - soft.detach() + soft;
}

torch::Tensor greedy_one_hot(const torch::Tensor& logits) {
  return torch::zeros_like(logits).scatter_(-1, logits.argmax(-1, true), 1.0);
}

BoxBounds box_bounds(const Space& space, const torch::Tensor& like) {
  auto options = torch::TensorOptions().dtype(like.dtype()).device(like.device());
  return {torch::tensor(space.low(), torch::kFloat32).to(options), torch::tensor(space.high(), torch::kFloat32).to(options)};
}

torch::Tensor gaussian_exploration(const torch::Tensor& mean, const BoxBounds& box, double std_fraction) {
  auto noisy = mean + torch::randn_like(mean) * (box.half_range() * std_fraction);
  return torch::max(torch::min(noisy, box.high), box.low);
}

torch::Tensor smoothed_target_actions(const torch::Tensor& mean, const BoxBounds& box, double std_fraction,
                                      double clip_fraction) {
  auto scale = box.half_range();
  auto noise = torch::max(torch::min(torch::randn_like(mean) * (scale * std_fraction), scale * clip_fraction),
                          -scale * clip_fraction);
  return torch::max(torch::min(mean + noise, box.high), box.low);
}

}  // namespace covey::rl
