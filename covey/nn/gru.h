// StackedGru: C independent GRU cells (PyTorch's GRUCell equations) run as batched matmuls.
//
// forward(x [C, N, in], h [C, N, H]) -> h' [C, N, H] with, per copy,
//   r = sigmoid(x W_ir + b_ir + h W_hr + b_hr),  z = sigmoid(x W_iz + b_iz + h W_hz + b_hz),
//   n = tanh(x W_in + b_in + r * (h W_hn + b_hn)),  h' = (1 - z) * n + z * h.
// Weights are orthogonal per gate, biases zero (MAPPO's RNNLayer initialisation).
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace covey::nn {

class StackedGruImpl : public torch::nn::Module {
 public:
  StackedGruImpl(int64_t copies, int64_t in, int64_t hidden);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& h);
  int64_t hidden() const { return hidden_; }

 private:
  int64_t hidden_;
  torch::Tensor w_input_, w_hidden_, b_input_, b_hidden_;  // [C, in|H, 3H], [C, 1, 3H]
};
TORCH_MODULE(StackedGru);

}  // namespace covey::nn
