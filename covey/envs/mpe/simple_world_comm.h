// mpe/simple_world_comm (simple_world_comm_v3): simple_tag with food, forests that hide agents,
// and a leader adversary who sees everything and speaks to the other adversaries.
//
// Agents: leadadversary_0, adversary_0..(num_adversaries-2) (size 0.075, accel 3, max speed 1),
// agent_0..(num_good-1) (size 0.045, accel 4, max speed 1.3); all collide; only the leader speaks
// (dim_c 4: Discrete(20) = move + 5 * word, or Box(9)). Landmarks, in order: obstacles landmark_*
// (size 0.2, colliding), food_* (0.03) and forest_* (0.3), fixed.
// Forests: an entity is in forest f when closer to it than the two sizes. Another agent is visible
// when the observer and it share a forest, or neither is in any forest, or the observer is the
// leader; a hidden agent's relative position (and velocity, for a good agent) reads [0, 0].
// Observation, adversaries and leader (34 by default): own p_vel, own p_pos, all landmarks
// relative, other agents relative, good agents' velocities, own in_forest flags (+1 / -1), the
// leader's c. Good agents (28): own p_vel, own p_pos, landmarks relative, other agents relative,
// in_forest flags, other good agents' velocities.
// Rewards: a good agent gets -5 per adversary touching it, -2 * simple_tag's boundary penalty per
// axis, +2 per food within the two sizes, -0.05 * its distance to the nearest food. Every
// adversary gets -0.1 * its distance to the nearest good agent, +5 per touching (good, adversary)
// pair. Reset: agents in [-1, 1]^2, all landmarks in [-0.9, 0.9]^2, then food and forests re-drawn
// (the reference draws them twice, and the second draw stands).
// Metrics, summed over the episode's steps: tags (touching (good, adversary) pairs, the count the
// reference's benchmark_data gives per adversary), food_eaten (touching (good agent, food) pairs,
// the contacts the +2 food reward pays for).
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleWorldComm {
 public:
  enum Metric { kTags, kFoodEaten, kNumMetrics };

  static std::vector<ParamDef> params();
  explicit SimpleWorldComm(const ParamValues& params);
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return -1; }
  double global_reward(const World&) const { return 0; }
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  void save_hidden(nlohmann::json&) const {}
  void load_hidden(const nlohmann::json&, const World&) {}

 private:
  // Bit f set when `entity` is inside forest f.
  uint32_t forest_mask(const World& world, int entity) const;
  double good_reward(const World& world, int agent) const;
  double adversary_reward(const World& world, int agent) const;
  int tags(const World& world) const;
  int food_contacts(const World& world) const;

  int num_good_, num_adversaries_, num_obstacles_, num_food_, num_forests_;
  // Entity indices of the first food and the first forest (obstacles come first).
  int first_food_, first_forest_;
};

}  // namespace covey::mpe
