// mpe/simple_spread (simple_spread_v3): N agents cover N landmarks without colliding.
//
// Observation (6N): own p_vel, own p_pos, every landmark relative, every other agent relative,
// every other agent's c (zeros: agents are silent). Reward: 0.5 * global + 0.5 * local by default,
// global = -sum over landmarks of the nearest agent's distance, local = -1 per other agent closer
// than the two sizes (0.3). Reset: agents then landmarks uniform in [-1, 1]^2.
// Metrics: collisions (colliding agent pairs, summed over steps), landmarks_covered (landmarks
// with an agent within 0.1 at the last step), min_dist_sum (sum of landmarks' nearest-agent
// distances at the last step), as the reference's benchmark_data.
// Entities (2N, features x, y, vx, vy, c0, c1): self (own p_pos, p_vel), then each landmark
// (relative p_pos), then each other agent in order (relative p_pos and its c). Velocities of
// others are not observed and stay 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimpleSpread : public ScenarioDefaults {
 public:
  enum Metric { kCollisions, kLandmarksCovered, kMinDistSum, kNumMetrics };
  // The reward penalises every collision between agents: an episode with one is unsafe.
  static SafetySpec safety() { return {{"collisions"}, "no two agents collided during the episode"}; }

  static std::vector<ParamDef> params() {
    return {
        ParamDef::integer("N", 3, 1, 64, "number of agents and of landmarks"),
        ParamDef::real("local_ratio", 0.5, 0.0, 1.0, "weight of the local (collision) reward against the global one"),
    };
  }

  explicit SimpleSpread(const ParamValues& params)
      : n_(static_cast<int>(params.get_int("N"))), local_ratio_(params.get_double("local_ratio")) {}

  void build(World& world) const {
    world.dim_c = 2;
    for (int i = 0; i < n_; ++i) world.add_agent("agent_" + std::to_string(i), 0.15, true, /*silent=*/true);
    for (int i = 0; i < n_; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.05, false);
  }

  // reset_world: agents (0.35, 0.35, 0.85), landmarks (0.25, 0.25, 0.25).
  void colours(const World& world, double* rgb) const {
    for (int e = 0; e < world.num_entities(); ++e) {
      set_colour(rgb, e, e < world.num_agents ? Colour{0.35, 0.35, 0.85} : Colour{0.25, 0.25, 0.25});
    }
  }

  int obs_size(const World& world, int) const {
    return 4 + 2 * world.num_landmarks + 2 * (world.num_agents - 1) + world.dim_c * (world.num_agents - 1);
  }

  void reset(World& world, RandomSource& random) {
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
    const int agents = world.num_agents;
    put_vel(out, world, agent);
    put_pos(out, world, agent);
    put_rel_range(out, world, agents, world.num_entities(), agent);
    put_rel_range(out, world, 0, agent, agent);
    put_rel_range(out, world, agent + 1, agents, agent);
    // Every other agent's c: the agents' c arrays are contiguous, so two runs around our own.
    const int dim_c = world.dim_c;
    put_range(out, world.c.data(), agent * dim_c);
    put_range(out, world.c.data() + (agent + 1) * dim_c, (agents - agent - 1) * dim_c);
  }

  EntityLayout entity_layout(const World& world, int) const {
    const int agents = world.num_agents;
    const int landmarks = world.num_landmarks;
    EntityLayout layout(1 + landmarks + agents - 1, {"x", "y", "vx", "vy", "c0", "c1"}, {"self", "landmark", "ally"},
                        "self (absolute position, velocity), each landmark, each other agent in order (relative "
                        "positions; an ally's c)");
    layout.add(0, {2, 3, 0, 1, -1, -1});
    for (int l = 0; l < landmarks; ++l) layout.add(1, {4 + 2 * l, 5 + 2 * l, -1, -1, -1, -1});
    const int rel = 4 + 2 * landmarks, comm = rel + 2 * (agents - 1);
    for (int j = 0; j < agents - 1; ++j) {
      layout.add(2, {rel + 2 * j, rel + 2 * j + 1, -1, -1, comm + 2 * j, comm + 2 * j + 1});
    }
    return layout;
  }

  double local_ratio() const { return local_ratio_; }

  double global_reward(const World& world) const {
    double reward = 0;
    for (int l = world.num_agents; l < world.num_entities(); ++l) {
      double nearest = distance(world, 0, l);
      for (int a = 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, l));
      reward -= nearest;
    }
    return reward;
  }

  double reward(const World& world, int agent) const {
    double reward = 0;
    for (int a = 0; a < world.num_agents; ++a) {
      if (a != agent && is_collision(world, a, agent)) reward -= 1.0;
    }
    return reward;
  }

  // global_reward, reward of every agent and update_metrics in one pass (see scenario.h).
  double rewards(const World& world, double* own, double* metrics) const {
    const int agents = world.num_agents;
    // Each colliding pair costs both agents 1 (is_collision is symmetric: distance squares the
    // differences) and counts once in the metric.
    for (int a = 0; a < agents; ++a) own[a] = 0;
    for (int a = 0; a < agents; ++a) {
      for (int b = a + 1; b < agents; ++b) {
        if (is_collision(world, a, b)) {
          own[a] -= 1.0;
          own[b] -= 1.0;
          metrics[kCollisions] += 1;
        }
      }
    }
    // One nearest distance per landmark serves the global reward and both landmark metrics. sqrt
    // is monotonic and correctly rounded, so the square root of the least squared distance is
    // exactly the least of the distances: one sqrt per landmark instead of one per agent.
    const double* px = world.px.data();
    const double* py = world.py.data();
    double global = 0, covered = 0, dist_sum = 0;
    for (int l = agents; l < world.num_entities(); ++l) {
      double nearest2 = std::numeric_limits<double>::infinity();
      for (int a = 0; a < agents; ++a) {
        const double dx = px[a] - px[l];
        const double dy = py[a] - py[l];
        nearest2 = std::min(nearest2, dx * dx + dy * dy);
      }
      const double nearest = std::sqrt(nearest2);
      global -= nearest;
      covered += nearest < 0.1;
      dist_sum += nearest;
    }
    metrics[kLandmarksCovered] = covered;
    metrics[kMinDistSum] = dist_sum;
    return global;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kCollisions, {"collisions", "colliding agent pairs, summed over the episode's steps"}},
        {kLandmarksCovered, {"landmarks_covered", "landmarks with an agent within 0.1 at the episode's last step"}},
        {kMinDistSum, {"min_dist_sum", "sum over landmarks of the nearest agent's distance at the last step"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    for (int a = 0; a < world.num_agents; ++a) {
      for (int b = a + 1; b < world.num_agents; ++b) metrics[kCollisions] += is_collision(world, a, b);
    }
    metrics[kLandmarksCovered] = 0;
    metrics[kMinDistSum] = 0;
    for (int l = world.num_agents; l < world.num_entities(); ++l) {
      double nearest = distance(world, 0, l);
      for (int a = 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, l));
      metrics[kLandmarksCovered] += nearest < 0.1;
      metrics[kMinDistSum] += nearest;
    }
  }

 private:
  int n_;
  double local_ratio_;
};

}  // namespace covey::mpe
