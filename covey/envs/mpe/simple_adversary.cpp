#include "covey/envs/mpe/simple_adversary.h"

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/landmark_choice.h"

namespace covey::mpe {

namespace {
constexpr double kAgentSize = 0.15;
constexpr double kLandmarkSize = 0.08;
}  // namespace

std::vector<ParamDef> SimpleAdversary::params() {
  return {ParamDef::integer("N", 2, 1, 64, "number of good agents and of landmarks")};
}

SimpleAdversary::SimpleAdversary(const ParamValues& params)
    : n_(static_cast<int>(params.get_int("N"))), goal_(kAdversaries + n_) {}

void SimpleAdversary::build(World& world) const {
  world.dim_c = 2;
  for (int i = 0; i < kAdversaries; ++i) {
    world.add_agent("adversary_" + std::to_string(i), kAgentSize, false, /*silent=*/true);
  }
  for (int i = 0; i < n_; ++i) world.add_agent("agent_" + std::to_string(i), kAgentSize, false, true);
  for (int i = 0; i < n_; ++i) world.add_landmark("landmark_" + std::to_string(i), kLandmarkSize, false);
}

int SimpleAdversary::obs_size(const World& world, int agent) const {
  const int size = 2 * world.num_landmarks + 2 * (world.num_agents - 1);
  return agent < kAdversaries ? size : size + 2;
}

void SimpleAdversary::reset(World& world, RandomSource& random) {
  goal_ = world.num_agents + static_cast<int>(random.integer_below(world.num_landmarks));
  place_uniformly(world, 0, world.num_entities(), 1, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
}

void SimpleAdversary::observe(const World& world, int agent, float* out) const {
  if (agent >= kAdversaries) put_rel(out, world, goal_, agent);
  for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
  for (int o = 0; o < world.num_agents; ++o) {
    if (o != agent) put_rel(out, world, o, agent);
  }
}

double SimpleAdversary::nearest_good_distance(const World& world) const {
  double nearest = distance(world, kAdversaries, goal_);
  for (int a = kAdversaries + 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, goal_));
  return nearest;
}

double SimpleAdversary::reward(const World& world, int agent) const {
  if (agent < kAdversaries) return -distance(world, agent, goal_);
  // Python's sum() starts from the integer 0.
  double adversaries = 0;
  for (int a = 0; a < kAdversaries; ++a) adversaries += distance(world, a, goal_);
  return -nearest_good_distance(world) + adversaries;
}

std::vector<MetricDef> SimpleAdversary::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kGoodGoalDist, {"good_goal_dist", "the nearest good agent's distance to the goal at the episode's last step"}},
      {kAdversaryGoalDist, {"adversary_goal_dist", "the adversary's distance to the goal at the episode's last step"}},
      {kGoodSuccess,
       {"good_success", "1 if the nearest good agent ends within 0.16 (twice the landmark size) of the goal"}},
      {kAdversarySuccess,
       {"adversary_success", "1 if the adversary ends within 0.16 (twice the landmark size) of the goal"}},
  });
}

void SimpleAdversary::update_metrics(const World& world, double* metrics) const {
  const double success_radius = 2 * world.size[goal_];
  metrics[kGoodGoalDist] = nearest_good_distance(world);
  metrics[kAdversaryGoalDist] = distance(world, 0, goal_);
  metrics[kGoodSuccess] = metrics[kGoodGoalDist] < success_radius;
  metrics[kAdversarySuccess] = metrics[kAdversaryGoalDist] < success_radius;
}

void SimpleAdversary::save_hidden(nlohmann::json& out) const {
  out["goal"] = "landmark_" + std::to_string(goal_ - (kAdversaries + n_));
}

void SimpleAdversary::load_hidden(const nlohmann::json& state, const World& world) {
  goal_ = load_landmark_choice(state, "goal", "goal", world);
}

}  // namespace covey::mpe
