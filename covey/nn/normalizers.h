// Running normalisers, as torch modules whose statistics are buffers (so a checkpoint of the
// module holds them and a resumed run continues them exactly).
//
// RunningMeanStd: mean and variance over every sample seen (Chan et al.'s parallel merge of batch
//   moments, in float64), per feature of `shape`. normalize(x) = clamp((x - mean) / sqrt(var +
//   1e-8), -clip, clip). Used for observations, and for rewards as EPyMARL's
//   standardise_rewards does.
// ValueNorm: MAPPO's value normaliser (onpolicy/utils/valuenorm.py): exponential moving averages
//   of the mean and the mean square with weight beta per update, debiased by the EMA of 1;
//   var = max(mean_sq - mean^2, 1e-2). Critics regress normalize(returns); denormalize maps their
//   outputs back to returns.
// ReturnScaler: divides rewards by the running standard deviation of the discounted return
//   G = gamma * G + r per (env, agent) stream (the "reward scaling" of PPO implementations); G
//   restarts at each episode end.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

namespace covey::nn {

class RunningMeanStdImpl : public torch::nn::Module {
 public:
  explicit RunningMeanStdImpl(std::vector<int64_t> shape, double clip = 10.0);
  // x: [..., shape]; every leading index is one sample.
  void update(const torch::Tensor& x);
  torch::Tensor normalize(const torch::Tensor& x) const;  // standardised and clipped, float32
  torch::Tensor mean() const { return mean_; }
  torch::Tensor var() const { return var_; }
  double count() const { return count_.item<double>(); }

 private:
  int64_t features_;
  double clip_;
  torch::Tensor mean_, var_, count_;  // float64
};
TORCH_MODULE(RunningMeanStd);

class ValueNormImpl : public torch::nn::Module {
 public:
  explicit ValueNormImpl(double beta = 0.99999);
  void update(const torch::Tensor& returns);  // one update from a batch of any shape
  torch::Tensor normalize(const torch::Tensor& x) const;
  torch::Tensor denormalize(const torch::Tensor& x) const;

 private:
  std::pair<torch::Tensor, torch::Tensor> mean_var() const;
  double beta_;
  torch::Tensor running_mean_, running_mean_sq_, debiasing_term_;  // float64 scalars
};
TORCH_MODULE(ValueNorm);

class ReturnScalerImpl : public torch::nn::Module {
 public:
  ReturnScalerImpl(std::vector<int64_t> stream_shape, double gamma);
  // rewards, episode_ended: stream_shape; updates the running return statistics, then returns
  // rewards / std(G).
  torch::Tensor scale(const torch::Tensor& rewards, const torch::Tensor& episode_ended);

 private:
  double gamma_;
  torch::Tensor returns_;  // [stream_shape] float64, discounted return so far per stream
  RunningMeanStd stats_;
};
TORCH_MODULE(ReturnScaler);

}  // namespace covey::nn
