// The last two parts of a gradient step, the norm clip and Adam, written as plain loops over each
// parameter's floats: for the hand-written kernel paths (covey/rl/mlp_kernel.h), where LibTorch's
// per-operation work in these two (some sixty small operations for an MLP's eight tensors) costs
// more than their arithmetic.
//
// Contract: clip_grad_norm_kernel(params, max_norm) is rl::clip_grad_norm: it returns the global
// 2-norm of the parameters' gradients (those defined) and, when max_norm > 0 and the norm exceeds
// it, scales them by max_norm / (norm + 1e-6), as torch::nn::utils::clip_grad_norm_ does.
// adam_step_kernel(optimizer) makes optimizer.step() of LibTorch 1.13's Adam (bias-corrected
// moments, eps added to sqrt(v / (1 - beta2^t)) before dividing), reading and writing the
// optimizer's own state, so checkpoints and a later optimizer.step() carry on from it. Both
// agree with LibTorch to float rounding (sums in double here). Parameters must be float32,
// contiguous, on the CPU; an optimizer with amsgrad or weight decay takes LibTorch's own step.
#pragma once

#include <vector>

#include <torch/torch.h>

namespace covey::rl {

double clip_grad_norm_kernel(const std::vector<torch::Tensor>& params, double max_norm);
void adam_step_kernel(torch::optim::Adam& optimizer);

}  // namespace covey::rl
