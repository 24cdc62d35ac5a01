// mpe/simple_tag (simple_tag_v3): slower adversaries chase faster good agents among obstacles.
//
// Agents: adversary_0..(num_adversaries-1) (size 0.075, accel 3, max speed 1), then
// agent_0..(num_good-1) (size 0.05, accel 4, max speed 1.3); obstacles landmark_* (size 0.2,
// colliding, fixed). Observation: own p_vel, own p_pos, obstacles relative, other agents relative,
// other good agents' velocities. Reward: a good agent gets -10 per adversary touching it and a
// boundary penalty per axis; every adversary gets +10 per touching (good, adversary) pair.
// Reset: agents uniform in [-1, 1]^2, obstacles in [-0.9, 0.9]^2.
// Metrics: tags (touching (good, adversary) pairs, summed over steps), out_of_bounds_steps
// (good-agent steps with |x| or |y| above 1).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleTag {
 public:
  enum Metric { kTags, kOutOfBoundsSteps, kNumMetrics };

  static std::vector<ParamDef> params();
  explicit SimpleTag(const ParamValues& params);
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return -1; }
  double global_reward(const World&) const { return 0; }
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  // reward of every agent and update_metrics in one pass (see mpe_env.h); returns 0 (no global).
  double rewards(const World& world, double* own, double* metrics) const;
  void save_hidden(nlohmann::json&) const {}
  void load_hidden(const nlohmann::json&, const World&) {}

 private:
  int tags(const World& world) const;
  int num_good_, num_adversaries_, num_obstacles_;
};

// simple_tag's boundary penalty for one coordinate's |x| (also used by simple_world_comm).
double boundary_penalty(double x);

}  // namespace covey::mpe
