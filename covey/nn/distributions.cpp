#include "covey/nn/distributions.h"

#include <cmath>

namespace covey::nn {

ActionDistribution ActionDistribution::categorical(const torch::Tensor& logits, const torch::Tensor& mask) {
  ActionDistribution d;
  d.discrete_ = true;
  torch::Tensor masked = logits;
  if (mask.defined()) masked = logits.masked_fill(mask.eq(0), -1e10);
  d.log_probs_ = torch::log_softmax(masked, -1);
  return d;
}

ActionDistribution ActionDistribution::gaussian(const torch::Tensor& mean, const torch::Tensor& log_std) {
  ActionDistribution d;
  d.discrete_ = false;
  d.mean_ = mean;
  d.log_std_ = log_std;
  return d;
}

torch::Tensor ActionDistribution::sample() const {
  if (discrete_) {
    const auto n = log_probs_.size(-1);
    auto flat = log_probs_.exp().reshape({-1, n});
    auto shape = log_probs_.sizes().vec();
    shape.pop_back();
    return torch::multinomial(flat, 1).reshape(shape);
  }
  return mean_ + std() * torch::randn_like(mean_);
}

torch::Tensor ActionDistribution::mode() const {
  if (discrete_) return log_probs_.argmax(-1);
  return mean_;
}

torch::Tensor ActionDistribution::log_prob(const torch::Tensor& action) const {
  if (discrete_) return log_probs_.gather(-1, action.unsqueeze(-1)).squeeze(-1);
  const auto log_std = log_std_.expand_as(mean_);
  const auto z = (action - mean_) * torch::exp(-log_std);
  return (-0.5 * z * z - log_std - 0.5 * std::log(2.0 * M_PI)).sum(-1);
}

torch::Tensor ActionDistribution::entropy() const {
  if (discrete_) return -(log_probs_.exp() * log_probs_).sum(-1);
  return (log_std_.expand_as(mean_) + 0.5 * (1.0 + std::log(2.0 * M_PI))).sum(-1);
}

torch::Tensor ActionDistribution::parameters() const {
  if (discrete_) return log_probs_;
  return torch::cat({mean_, log_std_.expand_as(mean_)}, -1);
}

ActionDistribution ActionDistribution::from_parameters(const torch::Tensor& parameters, bool discrete) {
  ActionDistribution d;
  d.discrete_ = discrete;
  if (discrete) {
    d.log_probs_ = parameters;
    return d;
  }
  const auto halves = parameters.chunk(2, -1);
  d.mean_ = halves[0];
  d.log_std_ = halves[1];
  return d;
}

torch::Tensor ActionDistribution::kl(const ActionDistribution& other) const {
  TORCH_CHECK(discrete_ == other.discrete_, "kl() between a categorical and a Gaussian distribution");
  if (discrete_) return (log_probs_.exp() * (log_probs_ - other.log_probs_)).sum(-1);
  // Per dimension: log(s_q / s_p) + (s_p^2 + (m_p - m_q)^2) / (2 s_q^2) - 1/2.
  const auto log_std_p = log_std_.expand_as(mean_), log_std_q = other.log_std_.expand_as(other.mean_);
  const auto var_ratio = torch::exp(2.0 * (log_std_p - log_std_q));
  const auto diff = (mean_ - other.mean_) * torch::exp(-log_std_q);
  return (log_std_q - log_std_p + 0.5 * (var_ratio + diff * diff) - 0.5).sum(-1);
}

}  // namespace covey::nn
