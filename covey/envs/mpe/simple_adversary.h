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

#include <algorithm>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimpleAdversary : public ScenarioDefaults {
 public:
  enum Metric { kGoodGoalDist, kAdversaryGoalDist, kGoodSuccess, kAdversarySuccess, kNumMetrics };

  static std::vector<ParamDef> params() {
    return {ParamDef::integer("N", 2, 1, 64, "number of good agents and of landmarks")};
  }

  explicit SimpleAdversary(const ParamValues& params)
      : n_(static_cast<int>(params.get_int("N"))), goal_(kAdversaries + n_) {}

  void build(World& world) const {
    world.dim_c = 2;
    for (int i = 0; i < kAdversaries; ++i) {
      world.add_agent("adversary_" + std::to_string(i), kAgentSize, false, /*silent=*/true);
    }
    for (int i = 0; i < n_; ++i) world.add_agent("agent_" + std::to_string(i), kAgentSize, false, true);
    for (int i = 0; i < n_; ++i) world.add_landmark("landmark_" + std::to_string(i), kLandmarkSize, false);
  }

  // reset_world: the adversary (0.85, 0.35, 0.35), the agents (0.35, 0.35, 0.85), landmarks
  // (0.15, 0.15, 0.15) but the goal (0.15, 0.65, 0.15).
  void colours(const World& world, double* rgb) const {
    for (int e = 0; e < world.num_entities(); ++e) {
      set_colour(rgb, e, e < kAdversaries ? Colour{0.85, 0.35, 0.35}
                         : e < world.num_agents ? Colour{0.35, 0.35, 0.85}
                         : e == goal_ ? Colour{0.15, 0.65, 0.15}
                                      : Colour{0.15, 0.15, 0.15});
    }
  }

  int obs_size(const World& world, int agent) const {
    const int size = 2 * world.num_landmarks + 2 * (world.num_agents - 1);
    return agent < kAdversaries ? size : size + 2;
  }

  void reset(World& world, RandomSource& random) {
    goal_ = world.num_agents + static_cast<int>(random.integer_below(world.num_landmarks));
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
    if (agent >= kAdversaries) put_rel(out, world, goal_, agent);
    for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
    for (int o = 0; o < world.num_agents; ++o) {
      if (o != agent) put_rel(out, world, o, agent);
    }
  }

  double reward(const World& world, int agent) const {
    if (agent < kAdversaries) return -distance(world, agent, goal_);
    // Python's sum() starts from the integer 0.
    double adversaries = 0;
    for (int a = 0; a < kAdversaries; ++a) adversaries += distance(world, a, goal_);
    return -nearest_good_distance(world) + adversaries;
  }

  // Entities (features x, y; all rel): adversary: each landmark, then each good agent (opponent);
  // good agent: the goal, each landmark, the adversary (opponent), each other good agent (ally).
  EntityLayout entity_layout(const World& world, int agent) const {
    const int landmarks = world.num_landmarks, good = world.num_agents - kAdversaries;
    if (agent < kAdversaries) {
      EntityLayout layout(landmarks + good, {"x", "y"}, {"landmark", "opponent"},
                          "each landmark, then each good agent, relative positions");
      for (int l = 0; l < landmarks; ++l) layout.add(0, {2 * l, 2 * l + 1});
      for (int j = 0; j < good; ++j) layout.add(1, {2 * (landmarks + j), 2 * (landmarks + j) + 1});
      return layout;
    }
    EntityLayout layout(1 + landmarks + world.num_agents - 1, {"x", "y"}, {"goal", "landmark", "opponent", "ally"},
                        "the goal, each landmark, the adversary, each other good agent, relative positions");
    layout.add(0, {0, 1});
    for (int l = 0; l < landmarks; ++l) layout.add(1, {2 + 2 * l, 3 + 2 * l});
    const int others = 2 + 2 * landmarks;
    layout.add(2, {others, others + 1});
    for (int j = 1; j < world.num_agents - 1; ++j) layout.add(3, {others + 2 * j, others + 2 * j + 1});
    return layout;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kGoodGoalDist, {"good_goal_dist", "the nearest good agent's distance to the goal at the episode's last step"}},
        {kAdversaryGoalDist, {"adversary_goal_dist", "the adversary's distance to the goal at the episode's last step"}},
        {kGoodSuccess,
         {"good_success", "1 if the nearest good agent ends within 0.16 (twice the landmark size) of the goal"}},
        {kAdversarySuccess,
         {"adversary_success", "1 if the adversary ends within 0.16 (twice the landmark size) of the goal"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    const double success_radius = 2 * world.size[goal_];
    metrics[kGoodGoalDist] = nearest_good_distance(world);
    metrics[kAdversaryGoalDist] = distance(world, 0, goal_);
    metrics[kGoodSuccess] = metrics[kGoodGoalDist] < success_radius;
    metrics[kAdversarySuccess] = metrics[kAdversaryGoalDist] < success_radius;
  }

  void save_hidden(nlohmann::json& out) const {
    out["goal"] = "landmark_" + std::to_string(goal_ - (kAdversaries + n_));
  }

  void load_hidden(const nlohmann::json& state, const World& world) {
    goal_ = load_landmark_choice(state, "goal", "goal", world);
  }

 private:
  static constexpr double kAgentSize = 0.15;
  static constexpr double kLandmarkSize = 0.08;
  static constexpr int kAdversaries = 1;
  double nearest_good_distance(const World& world) const {
    double nearest = distance(world, kAdversaries, goal_);
    for (int a = kAdversaries + 1; a < world.num_agents; ++a) nearest = std::min(nearest, distance(world, a, goal_));
    return nearest;
  }

  int n_;
  int goal_;  // entity index of the goal landmark
};

}  // namespace covey::mpe
