#include "covey/envs/mpe/simple_push.h"

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/landmark_choice.h"

namespace covey::mpe {

namespace {
constexpr double kSize = 0.05;  // Entity's default size, for agents and landmarks alike

// Landmark k's colour channel: np.array([0.1, 0.1, 0.1]) with color[k + 1] += 0.8.
double landmark_color(int landmark, int channel) { return channel == landmark + 1 ? 0.1 + 0.8 : 0.1; }
}  // namespace

void SimplePush::build(World& world) const {
  world.dim_c = 2;
  for (int i = 0; i < kAgents; ++i) {
    const bool adversary = i < kAdversaries;
    const std::string name = adversary ? "adversary_" + std::to_string(i) : "agent_" + std::to_string(i - kAdversaries);
    world.add_agent(name, kSize, /*collides=*/true, /*silent=*/true);
  }
  for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), kSize, false);
}

int SimplePush::obs_size(const World& world, int agent) const {
  const int size = 2 + 2 * world.num_landmarks + 2 * (world.num_agents - 1);
  return agent < kAdversaries ? size : size + 2 + 3 + 3 * world.num_landmarks;
}

void SimplePush::set_goal(int goal) {
  goal_ = goal;
  for (int k = 0; k < 3; ++k) agent_color_[k] = 0.25;
  agent_color_[goal - kAgents + 1] += 0.5;
}

void SimplePush::reset(World& world, RandomSource& random) {
  set_goal(kAgents + static_cast<int>(random.integer_below(kLandmarks)));
  place_uniformly(world, 0, world.num_entities(), 1, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
}

void SimplePush::observe(const World& world, int agent, float* out) const {
  put_vel(out, world, agent);
  const bool good = agent >= kAdversaries;
  if (good) {
    put_rel(out, world, goal_, agent);
    for (double channel : agent_color_) put(out, channel);
  }
  for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
  if (good) {
    for (int l = 0; l < world.num_landmarks; ++l) {
      for (int k = 0; k < 3; ++k) put(out, landmark_color(l, k));
    }
  }
  for (int o = 0; o < world.num_agents; ++o) {
    if (o != agent) put_rel(out, world, o, agent);
  }
}

double SimplePush::reward(const World& world, int agent) const {
  if (agent >= kAdversaries) return -distance(world, agent, goal_);
  double nearest = distance(world, kAdversaries, goal_);
  for (int a = kAdversaries + 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, goal_));
  return nearest - distance(world, goal_, agent);
}

std::vector<MetricDef> SimplePush::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kAgentGoalDist, {"agent_goal_dist", "the good agent's distance to the goal at the episode's last step"}},
      {kAdversaryGoalDist, {"adversary_goal_dist", "the adversary's distance to the goal at the episode's last step"}},
      {kContactSteps, {"contact_steps", "steps on which the adversary and the good agent touch (distance below 0.1)"}},
  });
}

void SimplePush::update_metrics(const World& world, double* metrics) const {
  metrics[kAgentGoalDist] = distance(world, 1, goal_);
  metrics[kAdversaryGoalDist] = distance(world, 0, goal_);
  metrics[kContactSteps] += is_collision(world, 0, 1);
}

void SimplePush::save_hidden(nlohmann::json& out) const {
  out["goal"] = "landmark_" + std::to_string(goal_ - kAgents);
}

void SimplePush::load_hidden(const nlohmann::json& state, const World& world) {
  set_goal(load_landmark_choice(state, "goal", "goal", world));
}

}  // namespace covey::mpe
