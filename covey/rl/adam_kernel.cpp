#include "covey/rl/adam_kernel.h"

#include <c10/util/string_utils.h>

#include <cmath>

namespace covey::rl {

double clip_grad_norm_kernel(const std::vector<torch::Tensor>& params, double max_norm) {
  double sum = 0;
  for (const auto& p : params) {
    if (!p.grad().defined()) continue;
    const float* g = p.grad().data_ptr<float>();
    for (int64_t i = 0, n = p.numel(); i < n; ++i) sum += static_cast<double>(g[i]) * g[i];
  }
  const double norm = std::sqrt(sum);
  const double coef = max_norm / (norm + 1e-6);
  if (max_norm > 0 && coef < 1.0) {
    const auto scale = static_cast<float>(coef);
    for (const auto& p : params) {
      if (!p.grad().defined()) continue;
      float* g = p.grad().data_ptr<float>();
      for (int64_t i = 0, n = p.numel(); i < n; ++i) g[i] *= scale;
    }
  }
  return norm;
}

void adam_step_kernel(torch::optim::Adam& optimizer) {
  for (auto& group : optimizer.param_groups()) {
    const auto& o = static_cast<const torch::optim::AdamOptions&>(group.options());
    if (o.amsgrad() || o.weight_decay() != 0) {
      optimizer.step();
      return;
    }
  }
  torch::NoGradGuard no_grad;
  auto& states = optimizer.state();
  for (auto& group : optimizer.param_groups()) {
    const auto& o = static_cast<const torch::optim::AdamOptions&>(group.options());
    const double beta1 = std::get<0>(o.betas()), beta2 = std::get<1>(o.betas());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      // The optimizer's own key for a parameter's state (LibTorch 1.13's Adam::step).
      auto& slot = states[c10::guts::to_string(p.unsafeGetTensorImpl())];
      if (!slot) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->step(0);
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        slot = std::move(fresh);
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*slot);
      state.step(state.step() + 1);
      const double correction1 = 1 - std::pow(beta1, state.step());
      const double correction2 = 1 - std::pow(beta2, state.step());
      const auto b1 = static_cast<float>(beta1), b2 = static_cast<float>(beta2);
      const auto one_minus_b1 = static_cast<float>(1 - beta1), one_minus_b2 = static_cast<float>(1 - beta2);
      const auto root_correction2 = static_cast<float>(std::sqrt(correction2));
      const auto eps = static_cast<float>(o.eps());
      const auto step_size = static_cast<float>(o.lr() / correction1);
      float* w = p.data_ptr<float>();
      const float* g = p.grad().data_ptr<float>();
      float* m = state.exp_avg().data_ptr<float>();
      float* v = state.exp_avg_sq().data_ptr<float>();
      for (int64_t i = 0, n = p.numel(); i < n; ++i) {
        m[i] = m[i] * b1 + g[i] * one_minus_b1;
        v[i] = v[i] * b2 + one_minus_b2 * g[i] * g[i];
        w[i] -= step_size * (m[i] / (std::sqrt(v[i]) / root_correction2 + eps));
      }
    }
  }
}

}  // namespace covey::rl
