// StackedLstm: C independent LSTM cells run as batched matmuls (deeprl_network's `lstm` layer,
// models/layers.py: gate order i, f, o, u).
//
// forward(x [C, N, in], h [C, N, H], c [C, N, H]) -> {h', c'} with, per copy,
//   z = x Wx + h Wh + b;  i, f, o = sigmoid(z_i), sigmoid(z_f), sigmoid(z_o);  u = tanh(z_u)
//   c' = f * c + i * u;   h' = o * tanh(c')
// Wx [C, in, 4H] and Wh [C, H, 4H] are orthogonal per copy with gain `gain` (the reference's
// ortho_init on the whole matrix, scale sqrt(2)); b [C, 1, 4H] starts at zero.
// lstm_parameters() lists exactly {Wx, Wh, b}: what ConsensusNet averages.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <torch/torch.h>

namespace covey::nn {

class StackedLstmImpl : public torch::nn::Module {
 public:
  StackedLstmImpl(int64_t copies, int64_t in, int64_t hidden, double gain);
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x, const torch::Tensor& h,
                                                  const torch::Tensor& c);
  int64_t hidden() const { return hidden_; }
  std::vector<torch::Tensor> lstm_parameters() const { return {w_input_, w_hidden_, bias_}; }

 private:
  int64_t hidden_;
  torch::Tensor w_input_, w_hidden_, bias_;
};
TORCH_MODULE(StackedLstm);

}  // namespace covey::nn
