#include "covey/envs/mpe/simple_spread.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "covey/envs/mpe/common.h"

namespace covey::mpe {

std::vector<ParamDef> SimpleSpread::params() {
  return {
      ParamDef::integer("N", 3, 1, 64, "number of agents and of landmarks"),
      ParamDef::real("local_ratio", 0.5, 0.0, 1.0, "weight of the local (collision) reward against the global one"),
  };
}

SimpleSpread::SimpleSpread(const ParamValues& params)
    : n_(static_cast<int>(params.get_int("N"))), local_ratio_(params.get_double("local_ratio")) {}

void SimpleSpread::build(World& world) const {
  world.dim_c = 2;
  for (int i = 0; i < n_; ++i) world.add_agent("agent_" + std::to_string(i), 0.15, true, /*silent=*/true);
  for (int i = 0; i < n_; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.05, false);
}

int SimpleSpread::obs_size(const World& world, int) const {
  return 4 + 2 * world.num_landmarks + 2 * (world.num_agents - 1) + world.dim_c * (world.num_agents - 1);
}

void SimpleSpread::reset(World& world, RandomSource& random) {
  place_uniformly(world, 0, world.num_entities(), 1, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
}

void SimpleSpread::observe(const World& world, int agent, float* out) const {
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

double SimpleSpread::global_reward(const World& world) const {
  double reward = 0;
  for (int l = world.num_agents; l < world.num_entities(); ++l) {
    double nearest = distance(world, 0, l);
    for (int a = 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, l));
    reward -= nearest;
  }
  return reward;
}

double SimpleSpread::reward(const World& world, int agent) const {
  double reward = 0;
  for (int a = 0; a < world.num_agents; ++a) {
    if (a != agent && is_collision(world, a, agent)) reward -= 1.0;
  }
  return reward;
}

double SimpleSpread::rewards(const World& world, double* own, double* metrics) const {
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

std::vector<MetricDef> SimpleSpread::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kCollisions, {"collisions", "colliding agent pairs, summed over the episode's steps"}},
      {kLandmarksCovered, {"landmarks_covered", "landmarks with an agent within 0.1 at the episode's last step"}},
      {kMinDistSum, {"min_dist_sum", "sum over landmarks of the nearest agent's distance at the last step"}},
  });
}

void SimpleSpread::update_metrics(const World& world, double* metrics) const {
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

}  // namespace covey::mpe
