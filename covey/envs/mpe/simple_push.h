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

#include <algorithm>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimplePush : public ScenarioDefaults {
 public:
  enum Metric { kAgentGoalDist, kAdversaryGoalDist, kContactSteps, kNumMetrics };

  explicit SimplePush(const ParamValues&) {}

  void build(World& world) const {
    world.dim_c = 2;
    for (int i = 0; i < kAgents; ++i) {
      const bool adversary = i < kAdversaries;
      const std::string name = adversary ? "adversary_" + std::to_string(i) : "agent_" + std::to_string(i - kAdversaries);
      world.add_agent(name, kSize, /*collides=*/true, /*silent=*/true);
    }
    for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), kSize, false);
  }

  // reset_world: the adversary (0.75, 0.25, 0.25), the good agent its goal-encoding colour,
  // landmark k 0.1 plus 0.8 in channel k + 1.
  void colours(const World& world, double* rgb) const {
    set_colour(rgb, 0, {0.75, 0.25, 0.25});
    set_colour(rgb, 1, {agent_color_[0], agent_color_[1], agent_color_[2]});
    for (int l = 0; l < world.num_landmarks; ++l) {
      set_colour(rgb, kAgents + l, {landmark_color(l, 0), landmark_color(l, 1), landmark_color(l, 2)});
    }
  }

  int obs_size(const World& world, int agent) const {
    const int size = 2 + 2 * world.num_landmarks + 2 * (world.num_agents - 1);
    return agent < kAdversaries ? size : size + 2 + 3 + 3 * world.num_landmarks;
  }

  void reset(World& world, RandomSource& random) {
    set_goal(kAgents + static_cast<int>(random.integer_below(kLandmarks)));
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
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

  double reward(const World& world, int agent) const {
    if (agent >= kAdversaries) return -distance(world, agent, goal_);
    double nearest = distance(world, kAdversaries, goal_);
    for (int a = kAdversaries + 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, goal_));
    return nearest - distance(world, goal_, agent);
  }

  // Entities: adversary (x, y, vx, vy): self (own p_vel), each landmark, the good agent (rel);
  // good agent (x, y, vx, vy, r, g, b): self (own p_vel, own colour), the goal (rel), each
  // landmark (rel, colour), the adversary (rel).
  EntityLayout entity_layout(const World& world, int agent) const {
    const int landmarks = world.num_landmarks;
    if (agent < kAdversaries) {
      EntityLayout layout(1 + landmarks + 1, {"x", "y", "vx", "vy"}, {"self", "landmark", "opponent"},
                          "self (velocity), each landmark, the good agent (relative positions)");
      layout.add(0, {-1, -1, 0, 1});
      for (int l = 0; l < landmarks; ++l) layout.add(1, {2 + 2 * l, 3 + 2 * l, -1, -1});
      layout.add(2, {2 + 2 * landmarks, 3 + 2 * landmarks, -1, -1});
      return layout;
    }
    EntityLayout layout(2 + landmarks + 1, {"x", "y", "vx", "vy", "r", "g", "b"},
                        {"self", "goal", "landmark", "opponent"},
                        "self (velocity, colour), the goal, each landmark (with its colour), the adversary "
                        "(relative positions)");
    layout.add(0, {-1, -1, 0, 1, 4, 5, 6});
    layout.add(1, {2, 3, -1, -1, -1, -1, -1});
    const int rel = 7, colours = 7 + 2 * landmarks;
    for (int l = 0; l < landmarks; ++l) {
      layout.add(2, {rel + 2 * l, rel + 2 * l + 1, -1, -1, colours + 3 * l, colours + 3 * l + 1, colours + 3 * l + 2});
    }
    const int other = colours + 3 * landmarks;
    layout.add(3, {other, other + 1, -1, -1, -1, -1, -1});
    return layout;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kAgentGoalDist, {"agent_goal_dist", "the good agent's distance to the goal at the episode's last step"}},
        {kAdversaryGoalDist, {"adversary_goal_dist", "the adversary's distance to the goal at the episode's last step"}},
        {kContactSteps, {"contact_steps", "steps on which the adversary and the good agent touch (distance below 0.1)"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    metrics[kAgentGoalDist] = distance(world, 1, goal_);
    metrics[kAdversaryGoalDist] = distance(world, 0, goal_);
    metrics[kContactSteps] += is_collision(world, 0, 1);
  }

  void save_hidden(nlohmann::json& out) const {
    out["goal"] = "landmark_" + std::to_string(goal_ - kAgents);
  }

  void load_hidden(const nlohmann::json& state, const World& world) {
    set_goal(load_landmark_choice(state, "goal", "goal", world));
  }

 private:
  static constexpr double kSize = 0.05;  // Entity's default size, for agents and landmarks alike

  // Landmark k's colour channel: np.array([0.1, 0.1, 0.1]) with color[k + 1] += 0.8.
  static double landmark_color(int landmark, int channel) { return channel == landmark + 1 ? 0.1 + 0.8 : 0.1; }

  static constexpr int kAdversaries = 1;
  static constexpr int kAgents = 2;
  static constexpr int kLandmarks = 2;
  void set_goal(int goal) {
    goal_ = goal;
    for (int k = 0; k < 3; ++k) agent_color_[k] = 0.25;
    agent_color_[goal - kAgents + 1] += 0.5;
  }

  int goal_ = kAgents;          // entity index of the goal landmark
  double agent_color_[3] = {};  // the good agent's colour, which encodes the goal
};

}  // namespace covey::mpe
