// train.blas_kernels (covey/train/process_setup.h): OpenBLAS switched to its AVX-512 kernels and
// back within one process, and the same products either way to float tolerance.
#include <gtest/gtest.h>

#include <stdexcept>

#include <torch/torch.h>

#include "covey/train/process_setup.h"

namespace covey::testing {
namespace {

TEST(BlasKernels, Avx512SwitchesOpenBlasToItsSkylakeXKernelsAndOpenblasSwitchesBack) {
  const std::string own = train::select_blas_kernels("openblas");
  if (own.empty()) GTEST_SKIP() << "the BLAS is not a runtime-dispatching OpenBLAS";
  torch::manual_seed(3);
  const torch::Tensor a = torch::randn({1200, 64}), b = torch::randn({64, 64});
  const torch::Tensor before = torch::mm(a, b);

  const std::string avx512 = train::select_blas_kernels("avx512");
  EXPECT_EQ(avx512, train::cpu_has_avx512() ? "SkylakeX" : own);
  const torch::Tensor with_avx512 = torch::mm(a, b);
  EXPECT_TRUE(torch::allclose(with_avx512, before, 1e-5, 1e-5));
  EXPECT_EQ(train::select_blas_kernels("avx512"), avx512) << "a second call keeps them";

  EXPECT_EQ(train::select_blas_kernels("openblas"), own);
  EXPECT_TRUE(torch::equal(torch::mm(a, b), before)) << "its own kernels give its own rounding back";
  EXPECT_THROW(train::select_blas_kernels("sse2"), std::invalid_argument);
}

}  // namespace
}  // namespace covey::testing
