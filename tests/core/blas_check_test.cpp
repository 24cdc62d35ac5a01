// The start-up BLAS check: which resolved library paths count as OpenBLAS, and that the check
// itself never throws whatever this machine has installed.
#include <gtest/gtest.h>

#include "covey/core/blas_check.h"

namespace covey {
namespace {

TEST(BlasCheck, RecognisesOpenBlasPaths) {
  EXPECT_TRUE(is_openblas_path("/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3"));
  EXPECT_TRUE(is_openblas_path("/opt/OpenBLAS/lib/libopenblas.so.0"));
  EXPECT_FALSE(is_openblas_path("/usr/lib/x86_64-linux-gnu/blas/libblas.so.3.11.0"));
  EXPECT_FALSE(is_openblas_path(""));
}

TEST(BlasCheck, WarningIsOneLineOrNothing) {
  const std::string warning = blas_warning();
  EXPECT_EQ(warning.find('\n'), std::string::npos);
  if (!warning.empty()) {
    EXPECT_NE(warning.find("OpenBLAS"), std::string::npos);
  }
}

}  // namespace
}  // namespace covey
