#include "covey/eval/comparison.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "covey/core/random.h"

namespace covey::eval {

namespace {

// A resample with replacement of values, drawn from rng.
std::vector<double> resample(const std::vector<double>& values, FastRandom& rng) {
  std::vector<double> out(values.size());
  for (auto& v : out) v = values[static_cast<size_t>(rng.integer_below(static_cast<int64_t>(values.size())))];
  return out;
}

Estimate with_interval(double value, std::vector<double> draws) {
  return {value, quantile(draws, 0.025), quantile(draws, 0.975)};
}

}  // namespace

double mean_of(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("mean of no values");
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<size_t>(std::floor(at));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

double interquartile_mean(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("interquartile mean of no values");
  std::sort(values.begin(), values.end());
  const size_t cut = values.size() / 4;
  return mean_of(std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(cut),
                                  values.end() - static_cast<std::ptrdiff_t>(cut)));
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("probability of improvement of no values");
  double wins = 0;
  for (double a : x) {
    for (double b : y) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  }
  return wins / static_cast<double>(x.size() * y.size());
}

Estimate bootstrap(const std::vector<double>& values, const std::function<double(const std::vector<double>&)>& statistic,
                   const BootstrapOptions& options, uint64_t stream) {
  if (values.empty()) throw std::invalid_argument("bootstrap of no values");
  FastRandom rng(derive_seed(options.seed, stream));
  std::vector<double> draws;
  draws.reserve(static_cast<size_t>(options.resamples));
  for (int64_t r = 0; r < options.resamples; ++r) draws.push_back(statistic(resample(values, rng)));
  return with_interval(statistic(values), std::move(draws));
}

Estimate bootstrap_improvement(const std::vector<double>& x, const std::vector<double>& y,
                               const BootstrapOptions& options, uint64_t stream) {
  if (x.empty() || y.empty()) throw std::invalid_argument("bootstrap of no values");
  FastRandom rng(derive_seed(options.seed, stream));
  std::vector<double> draws;
  draws.reserve(static_cast<size_t>(options.resamples));
  for (int64_t r = 0; r < options.resamples; ++r) {
    const auto rx = resample(x, rng);
    draws.push_back(probability_of_improvement(rx, resample(y, rng)));
  }
  return with_interval(probability_of_improvement(x, y), std::move(draws));
}

}  // namespace covey::eval
