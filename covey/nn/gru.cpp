#include "covey/nn/gru.h"

namespace covey::nn {

namespace {
torch::Tensor orthogonal_gates(int64_t copies, int64_t in, int64_t hidden) {
  auto w = torch::empty({copies, in, 3 * hidden});
  for (int64_t c = 0; c < copies; ++c) {
    for (int64_t g = 0; g < 3; ++g) {
      auto gate = torch::empty({hidden, in});
      torch::nn::init::orthogonal_(gate, 1.0);
      w[c].slice(1, g * hidden, (g + 1) * hidden).copy_(gate.t());
    }
  }
  return w;
}
}  // namespace

StackedGruImpl::StackedGruImpl(int64_t copies, int64_t in, int64_t hidden) : hidden_(hidden) {
  torch::NoGradGuard no_grad;
  w_input_ = register_parameter("w_input", orthogonal_gates(copies, in, hidden));
  w_hidden_ = register_parameter("w_hidden", orthogonal_gates(copies, hidden, hidden));
  b_input_ = register_parameter("b_input", torch::zeros({copies, 1, 3 * hidden}));
  b_hidden_ = register_parameter("b_hidden", torch::zeros({copies, 1, 3 * hidden}));
}

torch::Tensor StackedGruImpl::forward(const torch::Tensor& x, const torch::Tensor& h) {
  auto gi = torch::baddbmm(b_input_, x, w_input_).chunk(3, -1);
  auto gh = torch::baddbmm(b_hidden_, h, w_hidden_).chunk(3, -1);
  auto r = torch::sigmoid(gi[0] + gh[0]);
  auto z = torch::sigmoid(gi[1] + gh[1]);
  auto n = torch::tanh(gi[2] + r * gh[2]);
  return (1.0 - z) * n + z * h;
}

}  // namespace covey::nn
