// MlpKernel: one nn::Mlp's forward and backward written by hand over OpenBLAS's sgemm, for the CPU
// learners whose minibatches are so small that LibTorch's per-operation work (dispatch, autograd
// nodes, allocations) costs more than the arithmetic (docs/results/performance.md).
//
// Contract: MlpKernel(mlp) serves an nn::Mlp of one copy (options().copies == 1) whose parameters are
// float32 on the CPU. forward(x, rows) takes rows x in floats, row-major, and computes what
// nn::MlpImpl::forward computes ([input LayerNorm, eps 1e-5, biased variance] -> (x W + b ->
// activation) x layers -> x W + b), to float rounding, not bit for bit (sums run in another
// order). It returns rows x out floats, owned by the kernel and valid until its next forward.
// backward(grad_out) takes dL/dy for the rows of the last forward and writes dL/dtheta into every
// parameter's grad(), allocating it on first use and overwriting it (never accumulating); it
// computes no gradient for x. Parameters are read at every forward, so an optimiser may change
// them in place between calls. One kernel holds one forward's activations: a kernel per thread.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "covey/nn/mlp.h"

namespace covey::rl {

class MlpKernel {
 public:
  explicit MlpKernel(nn::Mlp& mlp);
  static bool supports(const nn::Mlp& mlp);  // one copy, float32 on the CPU

  const float* forward(const float* x, int64_t rows);
  void backward(const float* grad_out);

  int64_t in() const { return options_.in; }
  int64_t out() const { return options_.out; }

 private:
  nn::MlpOptions options_;
  std::vector<torch::Tensor> params_;  // nn::MlpImpl's registration order: [norm weight, bias], (W, b) per layer
  int64_t rows_ = 0;
  // One forward's record, row-major: the normalised input (xhat) when there is a LayerNorm; the
  // input of every linear layer (acts_[0] the network's input after the norm, acts_[l] hidden
  // layer l's activations); the output.
  std::vector<float> xhat_, output_;
  std::vector<std::vector<float>> acts_;
  std::vector<float> grad_a_, grad_b_;  // backward's gradients at layer inputs, alternating
};

}  // namespace covey::rl
