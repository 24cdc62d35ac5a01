// Comparing configurations by their per-seed final figures, the way rliable (Agarwal et al. 2021,
// "Deep RL at the Edge of the Statistical Precipice") and marl-eval (Gorsane et al. 2022) report
// them: the mean and the interquartile mean (IQM) of each configuration's seeds, and the
// probability of improvement of one configuration over another, each with a 95% percentile
// bootstrap interval.
//
// - interquartile_mean(): the mean of the values left after removing floor(n / 4) of the lowest
//   and as many of the highest (scipy.stats.trim_mean(x, 0.25), which rliable's IQM calls). With
//   fewer than 4 values nothing is removed and the IQM is the mean.
// - probability_of_improvement(x, y): P(X > Y) for a seed X of x and a seed Y of y drawn
//   independently, ties counting one half: the Mann-Whitney U statistic over (n m).
// - The bootstrap draws `resamples` resamples with replacement of each configuration's seeds
//   (of both, independently, for an improvement), from xoshiro256++ streams derived from (seed,
//   stream): the same inputs and seed give the same intervals everywhere. The interval is the
//   2.5% and 97.5% quantiles of the resampled statistic, linearly interpolated (numpy's default).
//
// With few seeds a bootstrap interval is much too narrow (three seeds give at most ten distinct
// resampled means); few_seeds() says when to warn.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace covey::eval {

struct Estimate {
  double value = 0;
  double ci95_low = 0;
  double ci95_high = 0;
};

struct BootstrapOptions {
  int64_t resamples = 2000;
  uint64_t seed = 0;
};

double mean_of(const std::vector<double>& values);
double interquartile_mean(std::vector<double> values);
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);

// statistic(values) with its bootstrap interval; `stream` keeps one estimate's draws apart from
// another's. Values must not be empty.
Estimate bootstrap(const std::vector<double>& values, const std::function<double(const std::vector<double>&)>& statistic,
                   const BootstrapOptions& options, uint64_t stream);
Estimate bootstrap_improvement(const std::vector<double>& x, const std::vector<double>& y,
                               const BootstrapOptions& options, uint64_t stream);

// The q-quantile (0 <= q <= 1) of values, linearly interpolated between order statistics.
double quantile(std::vector<double> values, double q);

// Fewer seeds than this make bootstrap intervals and probabilities of improvement mean little.
constexpr int64_t kFewSeeds = 5;
inline bool few_seeds(int64_t n) { return n < kFewSeeds; }

}  // namespace covey::eval
