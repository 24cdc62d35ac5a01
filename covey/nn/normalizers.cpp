#include "covey/nn/normalizers.h"

namespace covey::nn {

namespace {
int64_t product(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}
}  // namespace

RunningMeanStdImpl::RunningMeanStdImpl(std::vector<int64_t> shape, double clip)
    : features_(product(shape)), clip_(clip) {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  mean_ = register_buffer("mean", torch::zeros(shape, f64));
  var_ = register_buffer("var", torch::ones(shape, f64));
  // A tiny prior count, as the reference implementations start from, so the first update
  // takes the batch moments almost entirely.
  count_ = register_buffer("count", torch::full({}, 1e-4, f64));
}

void RunningMeanStdImpl::update(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  const auto shape = mean_.sizes();
  auto flat = x.to(torch::kFloat64).reshape({-1, features_});
  const double n = static_cast<double>(flat.size(0));
  if (n == 0) return;
  auto batch_mean = flat.mean(0).reshape(shape);
  auto batch_var = flat.var(0, /*unbiased=*/false).reshape(shape);
  const double count = count_.item<double>();
  const double total = count + n;
  auto delta = batch_mean - mean_;
  auto new_mean = mean_ + delta * (n / total);
  auto m2 = var_ * count + batch_var * n + delta * delta * (count * n / total);
  mean_.copy_(new_mean);
  var_.copy_(m2 / total);
  count_.fill_(total);
}

torch::Tensor RunningMeanStdImpl::normalize(const torch::Tensor& x) const {
  auto z = (x.to(torch::kFloat64) - mean_) / torch::sqrt(var_ + 1e-8);
  return z.clamp(-clip_, clip_).to(torch::kFloat32);
}

ValueNormImpl::ValueNormImpl(double beta) : beta_(beta) {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  running_mean_ = register_buffer("running_mean", torch::zeros({}, f64));
  running_mean_sq_ = register_buffer("running_mean_sq", torch::zeros({}, f64));
  debiasing_term_ = register_buffer("debiasing_term", torch::zeros({}, f64));
}

void ValueNormImpl::update(const torch::Tensor& returns) {
  torch::NoGradGuard no_grad;
  auto x = returns.detach().to(torch::kFloat64);
  running_mean_.mul_(beta_).add_(x.mean() * (1.0 - beta_));
  running_mean_sq_.mul_(beta_).add_((x * x).mean() * (1.0 - beta_));
  debiasing_term_.mul_(beta_).add_(1.0 - beta_);
}

std::pair<torch::Tensor, torch::Tensor> ValueNormImpl::mean_var() const {
  const auto d = debiasing_term_.clamp_min(1e-5);
  auto mean = running_mean_ / d;
  auto var = (running_mean_sq_ / d - mean * mean).clamp_min(1e-2);
  return {mean, var};
}

torch::Tensor ValueNormImpl::normalize(const torch::Tensor& x) const {
  auto [mean, var] = mean_var();
  return ((x.to(torch::kFloat64) - mean) / torch::sqrt(var)).to(x.scalar_type());
}

torch::Tensor ValueNormImpl::denormalize(const torch::Tensor& x) const {
  auto [mean, var] = mean_var();
  return (x.to(torch::kFloat64) * torch::sqrt(var) + mean).to(x.scalar_type());
}

ReturnScalerImpl::ReturnScalerImpl(std::vector<int64_t> stream_shape, double gamma)
    : gamma_(gamma), stats_(RunningMeanStd(std::vector<int64_t>{})) {
  returns_ = register_buffer("returns", torch::zeros(stream_shape, torch::kFloat64));
  register_module("stats", stats_);
}

torch::Tensor ReturnScalerImpl::scale(const torch::Tensor& rewards, const torch::Tensor& episode_ended) {
  torch::NoGradGuard no_grad;
  returns_.mul_(gamma_).add_(rewards.to(torch::kFloat64));
  stats_->update(returns_.reshape({-1}));
  auto scaled = rewards.to(torch::kFloat64) / torch::sqrt(stats_->var() + 1e-8);
  returns_.masked_fill_(episode_ended.to(torch::kBool), 0.0);
  return scaled.to(torch::kFloat32);
}

}  // namespace covey::nn
