#include "covey/env/episode_returns.h"

#include <algorithm>

namespace covey {

EpisodeReturns::EpisodeReturns(const VectorEnv& env) : agents_(env.spec().num_agents()) {
  for (const auto& g : env.spec().groups) group_sizes_.push_back(g.num_agents());
  partial_.assign(static_cast<size_t>(env.num_envs() * agents_), 0.0);
}

void EpisodeReturns::add_step(const VectorEnv& env) {
  for (int64_t k = 0; k < env.num_envs(); ++k) {
    double* returns = partial_.data() + k * agents_;
    for (size_t g = 0; g < group_sizes_.size(); ++g) {
      const int64_t a = group_sizes_[g];
      const double* reward = env.group(static_cast<int>(g)).reward.data() + k * a;
      for (int64_t i = 0; i < a; ++i) returns[i] += reward[i];
      returns += a;
    }
  }
}

std::vector<double> EpisodeReturns::finish(int64_t k) {
  std::vector<double> out;
  double* returns = partial_.data() + k * agents_;
  for (int64_t a : group_sizes_) {
    double sum = 0;
    for (int64_t i = 0; i < a; ++i) sum += returns[i];
    out.push_back(sum / static_cast<double>(a));
    std::fill(returns, returns + a, 0.0);
    returns += a;
  }
  return out;
}

}  // namespace covey
