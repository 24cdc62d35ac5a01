// The comparison statistics against hand computations: the interquartile mean's trimming, the
// probability of improvement's ties, numpy's quantile interpolation, and a bootstrap that a seed
// fixes and whose interval brackets its estimate.
#include "covey/eval/comparison.h"

#include <gtest/gtest.h>

namespace covey::eval {
namespace {

TEST(Comparison, InterquartileMeanTrimsAQuarterFromEachEnd) {
  // n = 8: the 2 lowest and the 2 highest go, leaving 3, 4, 5, 6.
  EXPECT_DOUBLE_EQ(interquartile_mean({8, 1, 7, 2, 6, 3, 5, 4}), 4.5);
  // n = 5: floor(5 / 4) = 1 from each end (scipy's trim_mean): 2, 3, 100 -> 35.
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 3, 100, 1000}), 35.0);
  // n = 3: nothing to trim, the mean.
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 6}), 3.0);
  EXPECT_THROW(interquartile_mean({}), std::invalid_argument);
}

TEST(Comparison, ProbabilityOfImprovementCountsTiesAsHalf) {
  // Against 2: 1 loses, 2 ties (0.5), 3 wins: 1.5 of 3 pairs.
  EXPECT_DOUBLE_EQ(probability_of_improvement({1, 2, 3}, {2}), 0.5);
  EXPECT_DOUBLE_EQ(probability_of_improvement({5, 6}, {1, 2, 3}), 1.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement({1, 2, 3}, {5, 6}), 0.0);
  // P(X > Y) + P(Y > X) = 1 with ties halved.
  const std::vector<double> x = {1, 4, 4, 7}, y = {2, 4, 6};
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y) + probability_of_improvement(y, x), 1.0);
}

TEST(Comparison, QuantilesInterpolateLinearlyAsNumpyDoes) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);  // numpy.quantile([1, 2, 3, 4], 0.25)
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.975), 3.925);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.5), 7.0);
}

TEST(Comparison, TheBootstrapIsFixedByItsSeedAndBracketsItsEstimate) {
  const std::vector<double> values = {-14.1, -14.2, -13.7, -15.0, -14.4, -13.9};
  const BootstrapOptions options{2000, 3};
  const Estimate a = bootstrap(values, mean_of, options, 0);
  const Estimate b = bootstrap(values, mean_of, options, 0);
  EXPECT_EQ(a.ci95_low, b.ci95_low);
  EXPECT_EQ(a.ci95_high, b.ci95_high);
  EXPECT_DOUBLE_EQ(a.value, mean_of(values));
  EXPECT_LT(a.ci95_low, a.value);
  EXPECT_GT(a.ci95_high, a.value);
  EXPECT_GE(a.ci95_low, -15.0);  // a resampled mean stays within the values
  EXPECT_LE(a.ci95_high, -13.7);
  const Estimate other = bootstrap(values, mean_of, BootstrapOptions{2000, 4}, 0);
  EXPECT_NE(other.ci95_low, a.ci95_low);
  // Identical values leave nothing to resample.
  const Estimate flat = bootstrap({2, 2, 2}, interquartile_mean, options, 1);
  EXPECT_EQ(flat.ci95_low, 2.0);
  EXPECT_EQ(flat.ci95_high, 2.0);
  // Separated configurations: every resample keeps P = 1.
  const Estimate sure = bootstrap_improvement({5, 6, 7}, {1, 2, 3}, options, 2);
  EXPECT_EQ(sure.value, 1.0);
  EXPECT_EQ(sure.ci95_low, 1.0);
  const Estimate mixed = bootstrap_improvement({1, 4, 4, 7}, {2, 4, 6}, options, 2);
  EXPECT_LT(mixed.ci95_low, mixed.value);
  EXPECT_GT(mixed.ci95_high, mixed.value);
}

}  // namespace
}  // namespace covey::eval
