// Summary statistics for evaluation reports.
//
// Summary of n values: mean, sample standard deviation (n - 1 in the denominator; 0 when n = 1)
// and a 95% confidence interval for the mean, mean +- t_{0.975, n-1} * std / sqrt(n) with
// Student's t quantile (so three seeds get the wide interval they deserve, t = 4.303). With
// n = 1 the interval is the single value.
#pragma once

#include <cstdint>
#include <vector>

namespace covey::eval {

struct Summary {
  int64_t count = 0;
  double mean = 0;
  double std = 0;
  double ci95_low = 0;
  double ci95_high = 0;
};

Summary summarize(const std::vector<double>& values);

// Student's t distribution: the CDF and the quantile (p in (0, 1)) for dof > 0 degrees of freedom.
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);

}  // namespace covey::eval
