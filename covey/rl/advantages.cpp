#include "covey/rl/advantages.h"

namespace covey::rl {

torch::Tensor bootstrap_values(const torch::Tensor& values_all, const torch::Tensor& final_values,
                               const torch::Tensor& continues, const torch::Tensor& truncated) {
  const int64_t steps = continues.size(0);
  return continues * values_all.slice(0, 1, steps + 1) + truncated * final_values;
}

torch::Tensor gae_advantages(const torch::Tensor& rewards, const torch::Tensor& values,
                             const torch::Tensor& next_values, const torch::Tensor& continues,
                             double gamma, double lambda) {
  const int64_t steps = rewards.size(0);
  auto deltas = rewards + gamma * next_values - values;
  auto advantages = torch::empty_like(rewards);
  auto running = torch::zeros_like(rewards[0]);
  for (int64_t t = steps - 1; t >= 0; --t) {
    running = deltas[t] + gamma * lambda * continues[t] * running;
    advantages[t].copy_(running);
  }
  return advantages;
}

torch::Tensor n_step_returns(const torch::Tensor& rewards, const torch::Tensor& next_values,
                             const torch::Tensor& continues, double gamma, int64_t n) {
  const int64_t steps = rewards.size(0);
  auto returns = torch::empty_like(rewards);
  for (int64_t t = 0; t < steps; ++t) {
    auto g = rewards[t].clone();
    auto alive = torch::ones_like(g);  // 1 while the window has not stopped yet
    double discount = 1.0;
    for (int64_t k = 0; k < n; ++k) {
      const int64_t u = t + k;
      // The window stops after step u when it is the n-th step, the rollout's last step, or an
      // episode's end; it then bootstraps from next_values[u] (0 after a termination).
      const bool last_in_window = k == n - 1 || u == steps - 1;
      auto stop_here = last_in_window ? alive : alive * (1.0 - continues[u]);
      g = g + discount * gamma * stop_here * next_values[u];
      if (last_in_window) break;
      alive = alive * continues[u];
      discount *= gamma;
      g = g + discount * alive * rewards[u + 1];
    }
    returns[t].copy_(g);
  }
  return returns;
}

}  // namespace covey::rl
