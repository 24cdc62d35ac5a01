#include "covey/rl/soft_actor_critic.h"

#include <cmath>

#include "covey/rl/losses.h"

namespace covey::rl {

PolicySample tanh_gaussian_sample(const torch::Tensor& mean, const torch::Tensor& log_std, const BoxBounds& box) {
  auto clamped = log_std.clamp(-20.0, 2.0);
  auto std = clamped.exp();
  auto eps = torch::randn_like(mean);
  auto u = mean + std * eps;
  auto t = torch::tanh(u);
  auto half_range = box.half_range();
  auto action = box.low + half_range * (t + 1.0);
  auto gaussian = -0.5 * eps * eps - clamped - 0.5 * std::log(2.0 * M_PI);
  auto log_prob = (gaussian - torch::log(1.0 - t * t + 1e-6) - torch::log(half_range)).sum(-1);
  return {action, log_prob};
}

PolicySample gumbel_softmax_sample(const torch::Tensor& logits) {
  auto y = gumbel_softmax_hard(logits, 1.0);
  return {y, (y * torch::log_softmax(logits, -1)).sum(-1)};
}

torch::Tensor temperature_loss(const torch::Tensor& log_alpha, const torch::Tensor& log_prob,
                               const torch::Tensor& active, double target_entropy) {
  return -masked_mean(log_alpha * (log_prob + target_entropy).detach(), active);
}

double target_entropy(bool discrete, int64_t width) {
  return discrete ? 0.5 * std::log(static_cast<double>(width)) : -static_cast<double>(width);
}

}  // namespace covey::rl
