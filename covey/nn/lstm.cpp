#include "covey/nn/lstm.h"

namespace covey::nn {

namespace {
torch::Tensor orthogonal_copies(int64_t copies, int64_t in, int64_t out, double gain) {
  auto w = torch::empty({copies, in, out});
  for (int64_t c = 0; c < copies; ++c) torch::nn::init::orthogonal_(w[c], gain);
  return w;
}
}  // namespace

StackedLstmImpl::StackedLstmImpl(int64_t copies, int64_t in, int64_t hidden, double gain) : hidden_(hidden) {
  torch::NoGradGuard no_grad;
  w_input_ = register_parameter("w_input", orthogonal_copies(copies, in, 4 * hidden, gain));
  w_hidden_ = register_parameter("w_hidden", orthogonal_copies(copies, hidden, 4 * hidden, gain));
  bias_ = register_parameter("bias", torch::zeros({copies, 1, 4 * hidden}));
}

std::pair<torch::Tensor, torch::Tensor> StackedLstmImpl::forward(const torch::Tensor& x, const torch::Tensor& h,
                                                                 const torch::Tensor& c) {
  auto z = torch::baddbmm(bias_, x, w_input_).baddbmm_(h, w_hidden_);
  auto gates = z.chunk(4, -1);
  auto i = torch::sigmoid(gates[0]);
  auto f = torch::sigmoid(gates[1]);
  auto o = torch::sigmoid(gates[2]);
  auto u = torch::tanh(gates[3]);
  auto c_next = f * c + i * u;
  return {o * torch::tanh(c_next), c_next};
}

}  // namespace covey::nn
