#include "covey/eval/curves.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "covey/eval/statistics.h"

namespace covey::eval {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> common_grid(const std::vector<std::vector<double>>& xs, int points) {
  if (points < 2) throw std::invalid_argument("a grid needs two points");
  double first = -std::numeric_limits<double>::infinity(), last = first;
  for (const auto& x : xs) {
    if (x.empty()) continue;
    first = std::max(first, x.front());
    last = std::max(last, x.back());
  }
  if (!std::isfinite(first)) return {};
  std::vector<double> grid(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) grid[static_cast<size_t>(i)] = first + (last - first) * i / (points - 1);
  return grid;
}

std::vector<double> interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& grid) {
  if (x.size() != y.size()) throw std::invalid_argument("interpolate: x and y differ in length");
  std::vector<double> px, py;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(y[i])) continue;
    px.push_back(x[i]);
    py.push_back(y[i]);
  }
  std::vector<double> out(grid.size(), kNaN);
  if (px.empty()) return out;
  for (size_t k = 0; k < grid.size(); ++k) {
    const double g = grid[k];
    if (g < px.front() || g > px.back()) continue;
    const size_t hi = static_cast<size_t>(std::lower_bound(px.begin(), px.end(), g) - px.begin());
    if (px[hi] == g || hi == 0) {
      out[k] = py[hi];
      continue;
    }
    const double t = (g - px[hi - 1]) / (px[hi] - px[hi - 1]);
    out[k] = py[hi - 1] + t * (py[hi] - py[hi - 1]);
  }
  return out;
}

Band band(const std::vector<std::vector<double>>& curves) {
  Band b;
  const size_t n = curves.empty() ? 0 : curves[0].size();
  for (size_t k = 0; k < n; ++k) {
    std::vector<double> values;
    for (const auto& c : curves) {
      if (!std::isnan(c.at(k))) values.push_back(c[k]);
    }
    b.count.push_back(static_cast<int>(values.size()));
    if (values.empty()) {
      b.mean.push_back(kNaN);
      b.low.push_back(kNaN);
      b.high.push_back(kNaN);
      continue;
    }
    const Summary s = summarize(values);
    b.mean.push_back(s.mean);
    b.low.push_back(s.ci95_low);
    b.high.push_back(s.ci95_high);
  }
  return b;
}

}  // namespace covey::eval
