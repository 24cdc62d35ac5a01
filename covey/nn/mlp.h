// Mlp: the feed-forward body of every actor and critic, optionally as C independent copies.
//
// Contract: forward(x) takes x of shape [C, N, in] and returns [C, N, out], where copy c maps
// row x[c, n] with its own weights (C = 1: one network shared by every row). C > 1 runs as one
// batched matmul (baddbmm), never a loop over copies, so a group of agents without parameter
// sharing still acts in one forward.
//
// Layers: [input LayerNorm] -> (Linear -> activation) x layers -> Linear(out). Weights are
// orthogonal with gain sqrt(2) for ReLU and 5/3 for tanh in the hidden layers (PyTorch's
// calculate_gain, as MAPPO's init does) and `out_gain` in the last layer (MAPPO: 0.01 for an
// actor's logits, 1 for a value); biases start at zero.
#pragma once

#include <cstdint>
#include <string>

#include <torch/torch.h>

#include "covey/nn/model_options.h"

namespace covey::nn {

struct MlpOptions {
  int64_t in = 0;
  int64_t hidden = 64;
  int64_t layers = 2;  // hidden layers; 0 makes a single linear map
  int64_t out = 1;
  Activation activation = Activation::kRelu;
  bool input_layer_norm = false;
  double out_gain = 1.0;
  int64_t copies = 1;
};

// C independent affine maps in -> out: weight [C, in, out], bias [C, 1, out].
class StackedLinearImpl : public torch::nn::Module {
 public:
  StackedLinearImpl(int64_t copies, int64_t in, int64_t out, double gain);
  torch::Tensor forward(const torch::Tensor& x);  // [C, N, in] -> [C, N, out]

 private:
  torch::Tensor weight_, bias_;
};
TORCH_MODULE(StackedLinear);

class MlpImpl : public torch::nn::Module {
 public:
  explicit MlpImpl(const MlpOptions& options);
  torch::Tensor forward(torch::Tensor x);  // [C, N, in] -> [C, N, out]
  const MlpOptions& options() const { return options_; }

 private:
  MlpOptions options_;
  torch::Tensor norm_weight_, norm_bias_;  // [C, 1, in] when input_layer_norm
  std::vector<StackedLinear> layers_;
};
TORCH_MODULE(Mlp);

}  // namespace covey::nn
