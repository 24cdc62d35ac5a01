// Learning curves of several runs of one configuration, put on one grid and summarised.
//
// common_grid(): `points` evenly spaced values from the largest first x of the runs to the largest
// last x (so every grid point has at least one run; the runs that ended earlier drop out).
// interpolate(): y at each grid value by linear interpolation between the run's points (x
// increasing; points whose y is NaN skipped), NaN outside the run's range.
// band(): per grid value, over the curves that have a value there, the mean and its 95%
// Student-t interval (eval::summarize; a single curve gives its value as both ends), and how
// many curves count.
#pragma once

#include <vector>

namespace covey::eval {

std::vector<double> common_grid(const std::vector<std::vector<double>>& xs, int points);
std::vector<double> interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& grid);

struct Band {
  std::vector<double> mean, low, high;
  std::vector<int> count;
};
Band band(const std::vector<std::vector<double>>& curves);

}  // namespace covey::eval
