// Learning curves on a common grid: the grid spans the runs, interpolation is linear and empty
// outside a run, and the band is the Student-t interval over the runs present at each point.
#include "covey/eval/curves.h"

#include <cmath>

#include <gtest/gtest.h>

namespace covey::eval {
namespace {

TEST(Curves, TheGridRunsFromTheLatestStartToTheLatestEnd) {
  const auto grid = common_grid({{100, 200, 300}, {50, 150, 250, 350, 450}}, 5);
  ASSERT_EQ(grid.size(), 5u);
  EXPECT_DOUBLE_EQ(grid.front(), 100.0);
  EXPECT_DOUBLE_EQ(grid.back(), 450.0);
  EXPECT_DOUBLE_EQ(grid[1], 187.5);
  EXPECT_TRUE(common_grid({{}, {}}, 5).empty());
}

TEST(Curves, InterpolationIsLinearSkipsEmptyCellsAndStopsAtTheRunsEnds) {
  const double nan = std::nan("");
  const auto y = interpolate({0, 10, 20, 30}, {0, 1, nan, 5}, {-5, 0, 5, 10, 20, 30, 35});
  EXPECT_TRUE(std::isnan(y[0]));
  EXPECT_DOUBLE_EQ(y[1], 0.0);
  EXPECT_DOUBLE_EQ(y[2], 0.5);
  EXPECT_DOUBLE_EQ(y[3], 1.0);
  EXPECT_DOUBLE_EQ(y[4], 3.0);  // between (10, 1) and (30, 5): the empty cell at 20 is skipped
  EXPECT_DOUBLE_EQ(y[5], 5.0);
  EXPECT_TRUE(std::isnan(y[6]));
}

TEST(Curves, TheBandIsTheStudentIntervalOverTheRunsPresent) {
  const double nan = std::nan("");
  const Band b = band({{1, 2, 3}, {3, 4, nan}});
  EXPECT_EQ(b.count, (std::vector<int>{2, 2, 1}));
  EXPECT_DOUBLE_EQ(b.mean[0], 2.0);
  // Two values 1 and 3: std sqrt(2), half-width t_{0.975, 1} * sqrt(2) / sqrt(2) = 12.706.
  EXPECT_NEAR(b.high[0] - b.mean[0], 12.7062, 1e-3);
  EXPECT_DOUBLE_EQ(b.mean[2], 3.0);  // one run: its value at both ends
  EXPECT_DOUBLE_EQ(b.low[2], 3.0);
  EXPECT_DOUBLE_EQ(b.high[2], 3.0);
}

}  // namespace
}  // namespace covey::eval
