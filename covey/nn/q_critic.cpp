#include "covey/nn/q_critic.h"

#include <stdexcept>
#include <string>

namespace covey::nn {

QCriticImpl::QCriticImpl(const QCriticOptions& options) : options_(options) {
  MlpOptions m;
  m.in = options.in;
  m.hidden = options.hidden;
  m.layers = options.layers;
  m.out = options.out;
  m.activation = options.activation;
  m.input_layer_norm = options.input_layer_norm;
  m.out_gain = 1.0;
  m.copies = options.share_parameters ? 1 : options.num_agents;
  if (options.heads < 1 || options.heads > 9) throw std::invalid_argument("QCritic: 1 to 9 heads");
  for (int64_t k = 0; k < options.heads; ++k) {
    // "q" + std::to_string(k) trips GCC 12's stringop-overflow false positive here.
    std::string name = "q";
    name += static_cast<char>('0' + k);
    heads_.push_back(register_module(name, Mlp(m)));
  }
}

torch::Tensor QCriticImpl::outputs(const torch::Tensor& x) {
  const int64_t rows = x.size(0), agents = x.size(1);
  const bool shared = options_.share_parameters;
  auto copies = shared ? x.reshape({1, rows * agents, x.size(2)}) : x.permute({1, 0, 2});
  std::vector<torch::Tensor> out;
  for (auto& head : heads_) {
    auto y = head->forward(copies);  // [C, N, out]
    out.push_back(shared ? y.reshape({rows, agents, options_.out}) : y.permute({1, 0, 2}));
  }
  return torch::stack(out, 2);
}

torch::Tensor QCriticImpl::forward(const torch::Tensor& x) {
  if (options_.out != 1) throw std::logic_error("QCritic::forward on a critic with several outputs per head");
  return outputs(x).squeeze(-1);
}

}  // namespace covey::nn
