// mpe/simple_push (simple_push_v3, "keep-away"): a good agent heads for the goal landmark, which
// only it knows; an adversary pushes it away from a goal it must infer.
//
// Agents: adversary_0, agent_0 (size 0.05, colliding: the soft contact pushes), silent; two
// landmarks landmark_0, landmark_1 (not colliding).
// Colours, observed by the good agent: landmark k is 0.1 everywhere plus 0.8 in channel k + 1;
// the good agent is 0.25 everywhere plus 0.5 in channel goal + 1 (so its colour tells the goal).
// Observation: adversary (8): own p_vel, landmarks relative, the other agent relative; good agent
// (19): own p_vel, the goal relative, own colour, landmarks relative, landmark colours, the other
// agent relative.
// Reward: good agent -|agent - goal|; adversary min over good agents |a - goal| - |adv - goal|.
// Reset: the goal (uniform over landmarks) first, then agents and landmarks in [-1, 1]^2.
// Hidden choice: "goal", the goal landmark's name.
// Metrics (the reference has no benchmark_data for this task):
//   agent_goal_dist      the good agent's distance to the goal at the episode's last step;
//   adversary_goal_dist  the adversary's distance to the goal at the last step;
//   contact_steps        steps on which the two agents touch (distance below 0.1).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimplePush {
 public:
  enum Metric { kAgentGoalDist, kAdversaryGoalDist, kContactSteps, kNumMetrics };

  static std::vector<ParamDef> params() { return {}; }
  explicit SimplePush(const ParamValues&) {}
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return -1; }
  double global_reward(const World&) const { return 0; }
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  void save_hidden(nlohmann::json& out) const;
  void load_hidden(const nlohmann::json& state, const World& world);

 private:
  static constexpr int kAdversaries = 1;
  static constexpr int kAgents = 2;
  static constexpr int kLandmarks = 2;
  void set_goal(int goal);
  int goal_ = kAgents;          // entity index of the goal landmark
  double agent_color_[3] = {};  // the good agent's colour, which encodes the goal
};

}  // namespace covey::mpe
