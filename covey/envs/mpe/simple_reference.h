// mpe/simple_reference (simple_reference_v3): two agents, each must reach a landmark that only the
// other agent knows, so both must learn to talk.
//
// Agents agent_0, agent_1 (size 0.05, no collisions, movable, speaking, dim_c 10); landmarks
// landmark_0..2 (colours red, green, blue). At reset each agent i draws goal_b (a landmark, agent_0
// first); goal_a is the other agent, who must reach it. Observation (21): own p_vel, landmarks
// relative, goal_b's colour, the other agent's c. Reward: local = -|goal_a - goal_b|, global =
// mean of the locals, mixed as (1 - local_ratio) * global + local_ratio * local. Actions:
// Discrete(50) (move = a % 5, word = a / 5) or Box(15) (move, then 10 word values).
// Reset: goal draws, then agents and landmarks uniform in [-1, 1]^2.
// Hidden state: "goals": {"agent_0": <agent_0's goal_b>, "agent_1": ...} (landmark names).
// Metrics (the reference has no benchmark_data here; thresholds as simple_spread's): goal_dist
// (mean over agents of |goal_a - goal_b| at the last step, i.e. -global reward) and goals_reached
// (agents within 0.1 of the landmark they must reach at the last step).
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "covey/core/error.h"
#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimpleReference {
 public:
  enum Metric { kGoalDist, kGoalsReached, kNumMetrics };
  static SafetySpec safety() { return {{}, "none: its agents and landmarks do not collide (the reference's collide False)"}; }

  static std::vector<ParamDef> params() {
    return {ParamDef::real("local_ratio", 0.5, 0.0, 1.0, "weight of each agent's own reward against the mean one")};
  }

  explicit SimpleReference(const ParamValues& params) : local_ratio_(params.get_double("local_ratio")) {}

  void build(World& world) const {
    world.dim_c = 10;
    for (int i = 0; i < kAgents; ++i) world.add_agent("agent_" + std::to_string(i), 0.05, false, /*silent=*/false);
    for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.05, false);
  }

  // reset_world: agent i's goal_a is the other agent, which takes the colour of agent i's goal_b;
  // landmarks red, green, blue.
  void colours(const World& world, double* rgb) const {
    for (int i = 0; i < kAgents; ++i) {
      const double* c = kLandmarkColor[goal_b_[other_agent(i)] - world.num_agents];
      set_colour(rgb, i, {c[0], c[1], c[2]});
    }
    for (int l = 0; l < world.num_landmarks; ++l) {
      set_colour(rgb, kAgents + l, {kLandmarkColor[l][0], kLandmarkColor[l][1], kLandmarkColor[l][2]});
    }
  }

  int obs_size(const World& world, int) const {
    return 2 + 2 * world.num_landmarks + 3 + world.dim_c * (world.num_agents - 1);
  }

  void reset(World& world, RandomSource& random) {
    // np_random.choice(landmarks) for agent_0, then agent_1, before any position.
    for (int i = 0; i < kAgents; ++i) goal_b_[i] = world.num_agents + static_cast<int>(random.integer_below(kLandmarks));
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
    put_vel(out, world, agent);
    for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
    for (double channel : kLandmarkColor[goal_b_[agent] - world.num_agents]) put(out, channel);
    for (int o = 0; o < world.num_agents; ++o) {
      if (o == agent) continue;
      for (int k = 0; k < world.dim_c; ++k) put(out, world.c[static_cast<size_t>(o) * world.dim_c + k]);
    }
  }

  double local_ratio() const { return local_ratio_; }

  double global_reward(const World& world) const {
    // sum(reward for agents) / len(agents), summed from 0 in agent order.
    double sum = 0;
    for (int i = 0; i < world.num_agents; ++i) sum += reward(world, i);
    return sum / world.num_agents;
  }

  double reward(const World& world, int agent) const { return -goal_distance(world, agent); }

  // Entities (x, y, vx, vy, r, g, b, c0..c9): self (own p_vel), each landmark (rel), the goal
  // (the colour of the landmark the other agent must reach), the other agent (its c).
  EntityLayout entity_layout(const World& world, int) const {
    const int landmarks = world.num_landmarks, dim_c = world.dim_c;
    std::vector<std::string> features = {"x", "y", "vx", "vy", "r", "g", "b"};
    for (int k = 0; k < dim_c; ++k) features.push_back("c" + std::to_string(k));
    EntityLayout layout(1 + landmarks + 1 + world.num_agents - 1, features, {"self", "landmark", "goal", "ally"},
                        "self (velocity), each landmark (relative position), the goal (colour of the landmark "
                        "the other agent must reach), the other agent (its c)");
    auto slot = [&](std::vector<std::pair<int, int>> set) {
      std::vector<int32_t> sources(features.size(), -1);
      for (auto [feature, index] : set) sources[feature] = index;
      return sources;
    };
    layout.add(0, slot({{2, 0}, {3, 1}}));
    for (int l = 0; l < landmarks; ++l) layout.add(1, slot({{0, 2 + 2 * l}, {1, 3 + 2 * l}}));
    const int colour = 2 + 2 * landmarks;
    layout.add(2, slot({{4, colour}, {5, colour + 1}, {6, colour + 2}}));
    for (int j = 0; j < world.num_agents - 1; ++j) {
      std::vector<std::pair<int, int>> c;
      for (int k = 0; k < dim_c; ++k) c.push_back({7 + k, colour + 3 + j * dim_c + k});
      layout.add(3, slot(c));
    }
    return layout;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kGoalDist,
         {"goal_dist", "mean over agents of the distance between goal_a (the other agent) and goal_b at the last step"}},
        {kGoalsReached, {"goals_reached", "agents within 0.1 of the landmark they must reach at the last step"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    double sum = 0;
    metrics[kGoalsReached] = 0;
    for (int i = 0; i < world.num_agents; ++i) {
      const double d = goal_distance(world, i);
      sum += d;
      metrics[kGoalsReached] += d < 0.1;
    }
    metrics[kGoalDist] = sum / world.num_agents;
  }

  void save_hidden(nlohmann::json& out) const {
    nlohmann::json goals = nlohmann::json::object();
    for (int i = 0; i < kAgents; ++i) {
      goals["agent_" + std::to_string(i)] = "landmark_" + std::to_string(goal_b_[i] - kAgents);
    }
    out["goals"] = std::move(goals);
  }

  void load_hidden(const nlohmann::json& state, const World& world) {
    const std::string expected = R"({"agent_0": <landmark>, "agent_1": <landmark>})";
    const auto it = state.find("goals");
    if (it == state.end() || !it->is_object()) {
      const std::string problem = it == state.end() ? "is missing" : "must be an object, got " + it->dump();
      throw InputError("goals " + problem + "; expected " + expected + " with landmarks " + landmark_names(world));
    }
    for (auto entry = it->begin(); entry != it->end(); ++entry) {
      const std::string& agent = entry.key();
      if (agent != world.names[0] && agent != world.names[1]) {
        throw InputError("goals." + agent + " names no agent; valid: " + world.names[0] + " " + world.names[1]);
      }
    }
    std::array<int, 2> goals{};
    for (int i = 0; i < kAgents; ++i) {
      goals[i] = load_landmark_choice(*it, world.names[i], "goals." + world.names[i], world);
    }
    goal_b_ = goals;
  }

 private:
  static constexpr int kAgents = 2;
  static constexpr int kLandmarks = 3;
  // reset_world's landmark colours; goal_b's colour is what its agent observes.
  static constexpr double kLandmarkColor[kLandmarks][3] = {{0.75, 0.25, 0.25}, {0.25, 0.75, 0.25}, {0.25, 0.25, 0.75}};
  // goal_a is the other of the two agents.
  static constexpr int other_agent(int agent) { return 1 - agent; }

  // |goal_a - goal_b| for `agent`: the other agent's distance to this agent's goal_b.
  double goal_distance(const World& world, int agent) const {
    return distance(world, other_agent(agent), goal_b_[agent]);
  }

  double local_ratio_;
  std::array<int, 2> goal_b_{};  // entity index of each agent's goal_b
};

}  // namespace covey::mpe
