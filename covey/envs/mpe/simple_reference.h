// mpe/simple_reference (simple_reference_v3): two agents, each must reach a landmark that only the
// other agent knows, so both must learn to talk.
//
// Agents agent_0, agent_1 (size 0.05, no collisions, movable, speaking, dim_c 10); landmarks
// landmark_0..2 (colours red, green, blue). At reset each agent i draws goal_b (a landmark, agent_0
// first); goal_a is the other agent, who must reach it. Observation (21): own p_vel, landmarks
// relative, goal_b's colour, the other agent's c. Reward: local = -|goal_a - goal_b|, global =
// mean of the locals, mixed as (1 - local_ratio) * global + local_ratio * local. Actions:
// Discrete(50) (move = a % 5, word = a / 5) or Box(15) (move, then 10 word values).
// Reset: goal draws, then agents and landmarks uniform in [-1, 1]^2.
// Hidden state: "goals": {"agent_0": <agent_0's goal_b>, "agent_1": ...} (landmark names).
// Metrics (the reference has no benchmark_data here; thresholds as simple_spread's): goal_dist
// (mean over agents of |goal_a - goal_b| at the last step, i.e. -global reward) and goals_reached
// (agents within 0.1 of the landmark they must reach at the last step).
#pragma once

#include <array>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleReference {
 public:
  enum Metric { kGoalDist, kGoalsReached, kNumMetrics };

  static std::vector<ParamDef> params();
  explicit SimpleReference(const ParamValues& params);
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return local_ratio_; }
  double global_reward(const World& world) const;
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  void save_hidden(nlohmann::json& out) const;
  void load_hidden(const nlohmann::json& state, const World& world);

 private:
  // |goal_a - goal_b| for `agent`: the other agent's distance to this agent's goal_b.
  double goal_distance(const World& world, int agent) const;
  double local_ratio_;
  std::array<int, 2> goal_b_{};  // entity index of each agent's goal_b
};

}  // namespace covey::mpe
