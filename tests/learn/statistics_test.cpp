// Student-t quantiles and the summaries evaluation reports print.
#include <cmath>

#include <gtest/gtest.h>

#include "covey/eval/statistics.h"

namespace covey::eval {
namespace {

TEST(Statistics, StudentTQuantilesMatchTables) {
  // Closed forms: tan(0.475 pi) for 1 dof, sqrt(1.805 / 0.0975) for 2.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174698, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302652729749464, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2621571628, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 999), 1.9623414611, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.2621571628, 1e-8);
  EXPECT_NEAR(student_t_cdf(0.0, 5), 0.5, 1e-15);
}

TEST(Statistics, SummaryOfThreeSeeds) {
  const Summary s = summarize({1.0, 2.0, 6.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.std, std::sqrt(7.0), 1e-12);
  const double half = 4.302652729749464 * std::sqrt(7.0) / std::sqrt(3.0);
  EXPECT_NEAR(s.ci95_low, 3.0 - half, 1e-9);
  EXPECT_NEAR(s.ci95_high, 3.0 + half, 1e-9);
}

TEST(Statistics, OneValueHasAPointInterval) {
  const Summary s = summarize({-9.5});
  EXPECT_EQ(s.count, 1);
  EXPECT_DOUBLE_EQ(s.std, 0.0);
  EXPECT_DOUBLE_EQ(s.ci95_low, -9.5);
  EXPECT_DOUBLE_EQ(s.ci95_high, -9.5);
}

}  // namespace
}  // namespace covey::eval
