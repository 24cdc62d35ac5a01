// The hand-written gradient clip and Adam step (covey/rl/adam_kernel.h) against LibTorch's: the
// same parameters, moments and norms to float rounding over several steps, clipped and not, and
// LibTorch's own step carrying on from the state the kernel left (what a checkpoint saves).
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/rl/adam_kernel.h"
#include "covey/rl/losses.h"

namespace covey::rl {
namespace {

std::vector<torch::Tensor> parameters(int64_t seed) {
  torch::manual_seed(seed);
  return {torch::randn({18, 64}).requires_grad_(true), torch::randn({64}).requires_grad_(true),
          torch::randn({64, 5}).requires_grad_(true)};
}

void set_gradients(std::vector<torch::Tensor>& params, int64_t step) {
  torch::manual_seed(100 + step);
  for (auto& p : params) p.mutable_grad() = torch::randn(p.sizes()) * (step % 2 == 0 ? 3.0 : 0.01);
}

TEST(AdamKernel, StepsAndClipsAsLibTorchDoes) {
  auto theirs = parameters(1), ours = parameters(1);
  const auto options = torch::optim::AdamOptions(1.5e-3).eps(1e-5);
  torch::optim::Adam their_adam(theirs, options), our_adam(ours, options);
  for (int64_t step = 0; step < 6; ++step) {
    set_gradients(theirs, step);
    set_gradients(ours, step);
    // Even steps have gradients far past the clip, odd ones far below it.
    const double their_norm = rl::clip_grad_norm(theirs, 10.0);
    const double our_norm = clip_grad_norm_kernel(ours, 10.0);
    EXPECT_NEAR(our_norm, their_norm, 1e-5 * their_norm);
    their_adam.step();
    if (step < 5) {
      adam_step_kernel(our_adam);
    } else {
      our_adam.step();  // LibTorch carries on from the kernel's state
    }
    for (size_t k = 0; k < ours.size(); ++k) {
      EXPECT_LE((ours[k] - theirs[k]).abs().max().item<double>(), 1e-5) << "step " << step << ", tensor " << k;
    }
  }
  for (size_t k = 0; k < ours.size(); ++k) {
    const auto key = [](const torch::Tensor& p) { return c10::guts::to_string(p.unsafeGetTensorImpl()); };
    auto& mine = static_cast<torch::optim::AdamParamState&>(*our_adam.state().at(key(ours[k])));
    auto& ref = static_cast<torch::optim::AdamParamState&>(*their_adam.state().at(key(theirs[k])));
    EXPECT_EQ(mine.step(), ref.step());
    EXPECT_TRUE(torch::allclose(mine.exp_avg(), ref.exp_avg(), 1e-5, 1e-7));
    EXPECT_TRUE(torch::allclose(mine.exp_avg_sq(), ref.exp_avg_sq(), 1e-5, 1e-9));
  }
}

TEST(AdamKernel, UnclippedNormIsReturnedAsIs) {
  auto params = parameters(2);
  set_gradients(params, 0);
  const auto before = params[0].grad().clone();
  const double norm = clip_grad_norm_kernel(params, 0.0);
  EXPECT_NEAR(norm, rl::clip_grad_norm(params, 0.0), 1e-5 * norm);
  EXPECT_TRUE(torch::equal(params[0].grad(), before));
}

}  // namespace
}  // namespace covey::rl
