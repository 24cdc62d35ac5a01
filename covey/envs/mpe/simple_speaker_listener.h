// mpe/simple_speaker_listener (simple_speaker_listener_v4, "cooperative communication"): a
// speaker that cannot move sees which landmark is the goal and says something; a listener that
// cannot see the goal hears it and must go there.
//
// Agents: speaker_0 (immovable, speaks, dim_c 3), listener_0 (movable, silent), both size 0.075
// and not colliding; landmarks landmark_0..2 (size 0.04) coloured (0.65, 0.15, 0.15),
// (0.15, 0.65, 0.15), (0.15, 0.15, 0.65).
// Observation: speaker (3): the goal landmark's colour; listener (11): own p_vel, landmarks
// relative, the speaker's c.
// Actions: speaker Discrete(3) (a one-hot word) or Box(3) (c taken raw); listener Discrete(5) or
// Box(5).
// Reward: both agents -|listener - goal|^2 (squared distance).
// Reset: the goal (uniform over landmarks) first, then agents and landmarks in [-1, 1]^2.
// Hidden choice: "goal", the goal landmark's name.
// Metrics, at the episode's last step (benchmark_data reports the reward, -distance^2):
//   listener_goal_dist  the listener's distance to the goal;
//   success             1 if that distance is below 0.1, the radius at which the reference's
//                       simple_spread benchmark counts a landmark as covered.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleSpeakerListener {
 public:
  enum Metric { kListenerGoalDist, kSuccess, kNumMetrics };

  static std::vector<ParamDef> params() { return {}; }
  explicit SimpleSpeakerListener(const ParamValues&) {}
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
  static constexpr int kSpeaker = 0;
  static constexpr int kListener = 1;
  static constexpr int kAgents = 2;
  static constexpr int kLandmarks = 3;
  int goal_ = kAgents;  // entity index of the goal landmark
};

}  // namespace covey::mpe
