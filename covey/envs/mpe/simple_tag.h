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

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

// simple_tag's boundary penalty for one coordinate's |x| (also used by simple_world_comm).
inline double boundary_penalty(double x) {
  if (x < 0.9) return 0;
  if (x < 1.0) return (x - 0.9) * 10;
  return std::min(std::exp(2 * x - 2), 10.0);
}

class SimpleTag : public ScenarioDefaults {
 public:
  enum Metric { kTags, kOutOfBoundsSteps, kNumMetrics };

  static std::vector<ParamDef> params() {
    return {
        ParamDef::integer("num_good", 1, 1, 64, "number of good (fleeing) agents"),
        ParamDef::integer("num_adversaries", 3, 1, 64, "number of adversaries (chasers)"),
        ParamDef::integer("num_obstacles", 2, 0, 64, "number of fixed obstacles"),
    };
  }

  explicit SimpleTag(const ParamValues& params)
      : num_good_(static_cast<int>(params.get_int("num_good"))),
        num_adversaries_(static_cast<int>(params.get_int("num_adversaries"))),
        num_obstacles_(static_cast<int>(params.get_int("num_obstacles"))) {}

  void build(World& world) const {
    world.dim_c = 2;
    for (int i = 0; i < num_adversaries_; ++i) {
      world.add_agent("adversary_" + std::to_string(i), 0.075, true, true, true, 3.0, 1.0);
    }
    for (int i = 0; i < num_good_; ++i) world.add_agent("agent_" + std::to_string(i), 0.05, true, true, true, 4.0, 1.3);
    for (int i = 0; i < num_obstacles_; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.2, true);
  }

  // reset_world: adversaries (0.85, 0.35, 0.35), good agents (0.35, 0.85, 0.35), landmarks 0.25.
  void colours(const World& world, double* rgb) const {
    for (int e = 0; e < world.num_entities(); ++e) {
      set_colour(rgb, e, e < num_adversaries_ ? Colour{0.85, 0.35, 0.35}
                         : e < world.num_agents ? Colour{0.35, 0.85, 0.35}
                                                : Colour{0.25, 0.25, 0.25});
    }
  }

  int obs_size(const World& world, int agent) const {
    const int other_good = num_good_ - (agent >= num_adversaries_ ? 1 : 0);
    return 4 + 2 * world.num_landmarks + 2 * (world.num_agents - 1) + 2 * other_good;
  }

  void reset(World& world, RandomSource& random) {
    place_uniformly(world, 0, world.num_agents, 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
    place_uniformly(world, world.num_agents, world.num_entities(), 0.9, random);
  }

  void observe(const World& world, int agent, float* out) const {
    put_vel(out, world, agent);
    put_pos(out, world, agent);
    put_rel_range(out, world, world.num_agents, world.num_entities(), agent);
    put_rel_range(out, world, 0, agent, agent);
    put_rel_range(out, world, agent + 1, world.num_agents, agent);
    for (int o = num_adversaries_; o < world.num_agents; ++o) {
      if (o != agent) put_vel(out, world, o);
    }
  }

  // Entities (x, y, vx, vy): self (own p_pos, p_vel), each obstacle (rel), every other agent in
  // order (rel; a good agent's velocity too, the only ones observed), an ally if on its side.
  EntityLayout entity_layout(const World& world, int agent) const {
    const int landmarks = world.num_landmarks, agents = world.num_agents;
    EntityLayout layout(1 + landmarks + agents - 1, {"x", "y", "vx", "vy"}, {"self", "landmark", "ally", "opponent"},
                        "self (absolute position, velocity), each obstacle, every other agent in order (relative "
                        "positions; good agents' velocities)");
    layout.add(0, {2, 3, 0, 1});
    for (int l = 0; l < landmarks; ++l) layout.add(1, {4 + 2 * l, 5 + 2 * l, -1, -1});
    const int rel = 4 + 2 * landmarks, vel = rel + 2 * (agents - 1);
    const bool adversary = agent < num_adversaries_;
    for (int o = 0, index = 0, good = 0; o < agents; ++o) {
      if (o == agent) continue;
      const bool other_adversary = o < num_adversaries_;
      const int kind = other_adversary == adversary ? 2 : 3;
      if (other_adversary) {
        layout.add(kind, {rel + 2 * index, rel + 2 * index + 1, -1, -1});
      } else {
        layout.add(kind, {rel + 2 * index, rel + 2 * index + 1, vel + 2 * good, vel + 2 * good + 1});
        ++good;
      }
      ++index;
    }
    return layout;
  }

  double reward(const World& world, int agent) const {
    double reward = 0;
    if (agent < num_adversaries_) return reward + 10 * tags(world);
    for (int a = 0; a < num_adversaries_; ++a) {
      if (is_collision(world, a, agent)) reward -= 10;
    }
    reward -= boundary_penalty(std::abs(world.px[agent]));
    reward -= boundary_penalty(std::abs(world.py[agent]));
    return reward;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kTags, {"tags", "touching (good agent, adversary) pairs, summed over the episode's steps"}},
        {kOutOfBoundsSteps, {"out_of_bounds_steps", "good-agent steps spent with |x| or |y| above 1"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    metrics[kTags] += tags(world);
    for (int g = num_adversaries_; g < world.num_agents; ++g) {
      metrics[kOutOfBoundsSteps] += std::abs(world.px[g]) > 1.0 || std::abs(world.py[g]) > 1.0;
    }
  }

  // reward of every agent and update_metrics in one pass (see scenario.h); returns 0 (no global).
  double rewards(const World& world, double* own, double* metrics) const {
    // One collision test per (good agent, adversary) pair serves the good agent's penalty, every
    // adversary's bonus and the tag metric (is_collision is symmetric).
    int count = 0;
    for (int g = num_adversaries_; g < world.num_agents; ++g) {
      double reward = 0;
      for (int a = 0; a < num_adversaries_; ++a) {
        if (is_collision(world, a, g)) {
          reward -= 10;
          ++count;
        }
      }
      const double ax = std::abs(world.px[g]), ay = std::abs(world.py[g]);
      reward -= boundary_penalty(ax);
      reward -= boundary_penalty(ay);
      own[g] = reward;
      metrics[kOutOfBoundsSteps] += ax > 1.0 || ay > 1.0;
    }
    for (int a = 0; a < num_adversaries_; ++a) own[a] = 0.0 + 10 * count;
    metrics[kTags] += count;
    return 0.0;
  }

 private:
  int tags(const World& world) const {
    int count = 0;
    for (int g = num_adversaries_; g < world.num_agents; ++g) {
      for (int a = 0; a < num_adversaries_; ++a) count += is_collision(world, g, a);
    }
    return count;
  }

  int num_good_, num_adversaries_, num_obstacles_;
};

}  // namespace covey::mpe
