#include "covey/nn/mlp.h"

#include <cmath>

#include "covey/core/error.h"

namespace covey::nn {

StackedLinearImpl::StackedLinearImpl(int64_t copies, int64_t in, int64_t out, double gain) {
  torch::NoGradGuard no_grad;
  auto weight = torch::empty({copies, in, out});
  for (int64_t c = 0; c < copies; ++c) {
    // orthogonal_ works on PyTorch's [out, in] layout; store the transpose for x @ W.
    auto w = torch::empty({out, in});
    torch::nn::init::orthogonal_(w, gain);
    weight[c].copy_(w.t());
  }
  weight_ = register_parameter("weight", weight);
  bias_ = register_parameter("bias", torch::zeros({copies, 1, out}));
}

torch::Tensor StackedLinearImpl::forward(const torch::Tensor& x) {
  if (weight_.size(0) == 1) return torch::addmm(bias_[0], x[0], weight_[0]).unsqueeze(0);
  return torch::baddbmm(bias_, x, weight_);
}

MlpImpl::MlpImpl(const MlpOptions& options) : options_(options) {
  const double hidden_gain = options.activation == Activation::kRelu ? std::sqrt(2.0) : 5.0 / 3.0;
  if (options.input_layer_norm) {
    norm_weight_ = register_parameter("norm_weight", torch::ones({options.copies, 1, options.in}));
    norm_bias_ = register_parameter("norm_bias", torch::zeros({options.copies, 1, options.in}));
  }
  int64_t width = options.in;
  for (int64_t l = 0; l < options.layers; ++l) {
    layers_.push_back(register_module("linear" + std::to_string(l),
                                      StackedLinear(options.copies, width, options.hidden, hidden_gain)));
    width = options.hidden;
  }
  layers_.push_back(register_module("linear" + std::to_string(options.layers),
                                    StackedLinear(options.copies, width, options.out, options.out_gain)));
}

torch::Tensor MlpImpl::forward(torch::Tensor x) {
  if (options_.input_layer_norm) {
    x = torch::layer_norm(x, {options_.in}) * norm_weight_ + norm_bias_;
  }
  for (size_t l = 0; l + 1 < layers_.size(); ++l) {
    x = layers_[l]->forward(x);
    x = options_.activation == Activation::kRelu ? torch::relu(x) : torch::tanh(x);
  }
  return layers_.back()->forward(x);
}

}  // namespace covey::nn
