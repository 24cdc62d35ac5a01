// mpe/simple_adversary (simple_adversary_v3, "physical deception"): N good agents know which of
// N landmarks is the goal; one adversary does not and must infer it from where they go.
//
// Agents: adversary_0, then agent_0..agent_{N-1}, all size 0.15, not colliding, silent;
// landmarks landmark_0..landmark_{N-1} (size 0.08). No velocities are observed.
// Observation: adversary (4N): every landmark relative, every other agent relative; good agent
// (4N + 2): the goal relative, every landmark relative, every other agent relative.
// Reward: adversary -|adv - goal|; every good agent the same
// -min over good agents |a - goal| + sum over adversaries |adv - goal|.
// Reset: the goal (uniform over landmarks) first, then agents and landmarks in [-1, 1]^2.
// Hidden choice: "goal", the goal landmark's name.
// Metrics, all at the episode's last step (benchmark_data reports the same distances squared):
//   good_goal_dist       the nearest good agent's distance to the goal;
//   adversary_goal_dist  the adversary's distance to the goal;
//   good_success         1 if the nearest good agent is within 2 * 0.08 of the goal;
//   adversary_success    1 if the adversary is. The radius is that of the reference's
//                        proximity rewards (present but switched off); success rates of both
//                        sides are what the MADDPG paper reports for this task.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleAdversary {
 public:
  enum Metric { kGoodGoalDist, kAdversaryGoalDist, kGoodSuccess, kAdversarySuccess, kNumMetrics };

  static std::vector<ParamDef> params();
  explicit SimpleAdversary(const ParamValues& params);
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
  double nearest_good_distance(const World& world) const;
  int n_;
  int goal_;  // entity index of the goal landmark
};

}  // namespace covey::mpe
