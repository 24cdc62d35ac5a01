// mpe/simple_spread (simple_spread_v3): N agents cover N landmarks without colliding.
//
// Observation (6N): own p_vel, own p_pos, every landmark relative, every other agent relative,
// every other agent's c (zeros: agents are silent). Reward: 0.5 * global + 0.5 * local by default,
// global = -sum over landmarks of the nearest agent's distance, local = -1 per other agent closer
// than the two sizes (0.3). Reset: agents then landmarks uniform in [-1, 1]^2.
// Metrics: collisions (colliding agent pairs, summed over steps), landmarks_covered (landmarks
// with an agent within 0.1 at the last step), min_dist_sum (sum of landmarks' nearest-agent
// distances at the last step), as the reference's benchmark_data.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleSpread {
 public:
  enum Metric { kCollisions, kLandmarksCovered, kMinDistSum, kNumMetrics };

  static std::vector<ParamDef> params();
  explicit SimpleSpread(const ParamValues& params);
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return local_ratio_; }
  double global_reward(const World& world) const;
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  // global_reward, reward of every agent and update_metrics in one pass (see mpe_env.h).
  double rewards(const World& world, double* own, double* metrics) const;
  void save_hidden(nlohmann::json&) const {}
  void load_hidden(const nlohmann::json&, const World&) {}

 private:
  int n_;
  double local_ratio_;
};

}  // namespace covey::mpe
