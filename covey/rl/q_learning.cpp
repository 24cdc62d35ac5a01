#include "covey/rl/q_learning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace covey::rl {

namespace {
torch::Tensor masked_q(const torch::Tensor& q, const torch::Tensor& mask) {
  if (!mask.defined()) return q;
  return q.masked_fill(mask.eq(0), -std::numeric_limits<float>::infinity());
}
}  // namespace

torch::Tensor masked_argmax(const torch::Tensor& q, const torch::Tensor& mask) {
  return masked_q(q, mask).argmax(-1);
}

torch::Tensor next_state_values(const torch::Tensor& target_q, const torch::Tensor& online_q,
                                const torch::Tensor& mask, bool double_q) {
  if (!double_q) return masked_q(target_q, mask).amax(-1);
  return target_q.gather(-1, masked_argmax(online_q, mask).unsqueeze(-1)).squeeze(-1);
}

torch::Tensor td_targets(const torch::Tensor& returns, const torch::Tensor& discounts,
                         const torch::Tensor& next_values) {
  return returns + discounts * next_values;
}

torch::Tensor epsilon_greedy(const torch::Tensor& q, const torch::Tensor& mask, double epsilon) {
  auto greedy = masked_argmax(q, mask);
  if (epsilon <= 0) return greedy;
  auto legal = mask.defined() ? mask.to(torch::kFloat32) : torch::ones_like(q, q.options().dtype(torch::kFloat32));
  const int64_t n = q.size(-1);
  auto random = torch::multinomial(legal.reshape({-1, n}), 1).reshape(greedy.sizes());
  auto explore = torch::rand(greedy.sizes(), q.options().dtype(torch::kFloat32)).lt(epsilon);
  return torch::where(explore, random, greedy);
}

double linear_schedule(double start, double finish, int64_t steps, int64_t t) {
  if (steps <= 0 || t >= steps) return finish;
  const double f = static_cast<double>(std::max<int64_t>(t, 0)) / static_cast<double>(steps);
  return start + f * (finish - start);
}

double exponential_schedule(double start, double finish, int64_t steps, int64_t t) {
  if (steps <= 0 || t >= steps || start <= 0.0 || finish <= 0.0) return finish;
  const double f = static_cast<double>(std::max<int64_t>(t, 0)) / static_cast<double>(steps);
  return start * std::pow(finish / start, f);
}

torch::Tensor partial_targets(const torch::Tensor& old, const torch::Tensor& target, double rate) {
  return (1.0 - rate) * old + rate * target;
}

void soft_update(torch::nn::Module& target, torch::nn::Module& online, double tau) {
  torch::NoGradGuard no_grad;
  auto copy = [tau](std::vector<torch::Tensor> to, std::vector<torch::Tensor> from) {
    if (to.size() != from.size()) throw std::logic_error("soft_update: modules of different structure");
    for (size_t i = 0; i < to.size(); ++i) {
      if (tau >= 1.0 || !to[i].is_floating_point()) {
        to[i].copy_(from[i]);
      } else {
        to[i].lerp_(from[i], tau);
      }
    }
  };
  copy(target.parameters(), online.parameters());
  copy(target.buffers(), online.buffers());
}

}  // namespace covey::rl
