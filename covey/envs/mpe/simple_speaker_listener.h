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

#include <algorithm>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimpleSpeakerListener : public ScenarioDefaults {
 public:
  enum Metric { kListenerGoalDist, kSuccess, kNumMetrics };

  explicit SimpleSpeakerListener(const ParamValues&) {}

  void build(World& world) const {
    world.dim_c = 3;
    world.add_agent("speaker_0", kAgentSize, false, /*silent=*/false, /*movable=*/false);
    world.add_agent("listener_0", kAgentSize, false, /*silent=*/true, /*movable=*/true);
    for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), kLandmarkSize, false);
  }

  // reset_world: agents (0.25, 0.25, 0.25), but the listener (the speaker's goal_a) takes the
  // goal landmark's colour plus 0.45; landmarks their own colours.
  void colours(const World& world, double* rgb) const {
    set_colour(rgb, 0, {0.25, 0.25, 0.25});
    set_colour(rgb, 1, {landmark_color(goal_ - kAgents, 0) + 0.45, landmark_color(goal_ - kAgents, 1) + 0.45,
                        landmark_color(goal_ - kAgents, 2) + 0.45});
    for (int l = 0; l < world.num_landmarks; ++l) {
      set_colour(rgb, kAgents + l, {landmark_color(l, 0), landmark_color(l, 1), landmark_color(l, 2)});
    }
  }

  int obs_size(const World& world, int agent) const {
    return agent == kSpeaker ? 3 : 2 + 2 * world.num_landmarks + world.dim_c;
  }

  void reset(World& world, RandomSource& random) {
    goal_ = kAgents + static_cast<int>(random.integer_below(kLandmarks));
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
    if (agent == kSpeaker) {
      for (int k = 0; k < 3; ++k) put(out, landmark_color(goal_ - kAgents, k));
      return;
    }
    put_vel(out, world, agent);
    for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
    for (int k = 0; k < world.dim_c; ++k) put(out, world.c[static_cast<size_t>(kSpeaker) * world.dim_c + k]);
  }

  double reward(const World& world, int) const {
    const double dx = world.px[kListener] - world.px[goal_];
    const double dy = world.py[kListener] - world.py[goal_];
    return -(dx * dx + dy * dy);
  }

  // Entities: speaker (r, g, b): the goal's colour; listener (x, y, vx, vy, c0, c1, c2): self
  // (own p_vel), each landmark (rel), the speaker (its c).
  EntityLayout entity_layout(const World& world, int agent) const {
    if (agent == kSpeaker) {
      EntityLayout layout(1, {"r", "g", "b"}, {"goal"}, "the goal landmark's colour");
      layout.add(0, {0, 1, 2});
      return layout;
    }
    const int landmarks = world.num_landmarks;
    EntityLayout layout(1 + landmarks + 1, {"x", "y", "vx", "vy", "c0", "c1", "c2"}, {"self", "landmark", "ally"},
                        "self (velocity), each landmark (relative position), the speaker (its c)");
    layout.add(0, {-1, -1, 0, 1, -1, -1, -1});
    for (int l = 0; l < landmarks; ++l) layout.add(1, {2 + 2 * l, 3 + 2 * l, -1, -1, -1, -1, -1});
    const int c = 2 + 2 * landmarks;
    layout.add(2, {-1, -1, -1, -1, c, c + 1, c + 2});
    return layout;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kListenerGoalDist, {"listener_goal_dist", "the listener's distance to the goal at the episode's last step"}},
        {kSuccess, {"success", "1 if the listener ends within 0.1 of the goal"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    metrics[kListenerGoalDist] = distance(world, kListener, goal_);
    metrics[kSuccess] = metrics[kListenerGoalDist] < kSuccessRadius;
  }

  void save_hidden(nlohmann::json& out) const {
    out["goal"] = "landmark_" + std::to_string(goal_ - kAgents);
  }

  void load_hidden(const nlohmann::json& state, const World& world) {
    goal_ = load_landmark_choice(state, "goal", "goal", world);
  }

 private:
  static constexpr double kAgentSize = 0.075;
  static constexpr double kLandmarkSize = 0.04;
  // Landmark k's colour: 0.65 in channel k, 0.15 elsewhere (reset_world).
  static double landmark_color(int landmark, int channel) { return channel == landmark ? 0.65 : 0.15; }

  static constexpr double kSuccessRadius = 0.1;
  static constexpr int kSpeaker = 0;
  static constexpr int kListener = 1;
  static constexpr int kAgents = 2;
  static constexpr int kLandmarks = 3;
  int goal_ = kAgents;  // entity index of the goal landmark
};

}  // namespace covey::mpe
