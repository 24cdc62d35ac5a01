#include "covey/envs/mpe/simple_speaker_listener.h"

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/landmark_choice.h"

namespace covey::mpe {

namespace {
constexpr double kAgentSize = 0.075;
constexpr double kLandmarkSize = 0.04;
// Landmark k's colour: 0.65 in channel k, 0.15 elsewhere (reset_world).
double landmark_color(int landmark, int channel) { return channel == landmark ? 0.65 : 0.15; }
constexpr double kSuccessRadius = 0.1;
}  // namespace

void SimpleSpeakerListener::build(World& world) const {
  world.dim_c = 3;
  world.add_agent("speaker_0", kAgentSize, false, /*silent=*/false, /*movable=*/false);
  world.add_agent("listener_0", kAgentSize, false, /*silent=*/true, /*movable=*/true);
  for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), kLandmarkSize, false);
}

int SimpleSpeakerListener::obs_size(const World& world, int agent) const {
  return agent == kSpeaker ? 3 : 2 + 2 * world.num_landmarks + world.dim_c;
}

void SimpleSpeakerListener::reset(World& world, RandomSource& random) {
  goal_ = kAgents + static_cast<int>(random.integer_below(kLandmarks));
  place_uniformly(world, 0, world.num_entities(), 1, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
}

void SimpleSpeakerListener::observe(const World& world, int agent, float* out) const {
  if (agent == kSpeaker) {
    for (int k = 0; k < 3; ++k) put(out, landmark_color(goal_ - kAgents, k));
    return;
  }
  put_vel(out, world, agent);
  for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
  for (int k = 0; k < world.dim_c; ++k) put(out, world.c[static_cast<size_t>(kSpeaker) * world.dim_c + k]);
}

double SimpleSpeakerListener::reward(const World& world, int) const {
  const double dx = world.px[kListener] - world.px[goal_];
  const double dy = world.py[kListener] - world.py[goal_];
  return -(dx * dx + dy * dy);
}

std::vector<MetricDef> SimpleSpeakerListener::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kListenerGoalDist, {"listener_goal_dist", "the listener's distance to the goal at the episode's last step"}},
      {kSuccess, {"success", "1 if the listener ends within 0.1 of the goal"}},
  });
}

void SimpleSpeakerListener::update_metrics(const World& world, double* metrics) const {
  metrics[kListenerGoalDist] = distance(world, kListener, goal_);
  metrics[kSuccess] = metrics[kListenerGoalDist] < kSuccessRadius;
}

void SimpleSpeakerListener::save_hidden(nlohmann::json& out) const {
  out["goal"] = "landmark_" + std::to_string(goal_ - kAgents);
}

void SimpleSpeakerListener::load_hidden(const nlohmann::json& state, const World& world) {
  goal_ = load_landmark_choice(state, "goal", "goal", world);
}

}  // namespace covey::mpe
