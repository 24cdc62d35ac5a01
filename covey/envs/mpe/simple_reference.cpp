#include "covey/envs/mpe/simple_reference.h"

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/landmark_choice.h"

namespace covey::mpe {

namespace {
constexpr int kAgents = 2;
constexpr int kLandmarks = 3;
// reset_world's landmark colours; goal_b's colour is what its agent observes.
constexpr double kLandmarkColor[kLandmarks][3] = {{0.75, 0.25, 0.25}, {0.25, 0.75, 0.25}, {0.25, 0.25, 0.75}};
// goal_a is the other of the two agents.
constexpr int other_agent(int agent) { return 1 - agent; }
}  // namespace

std::vector<ParamDef> SimpleReference::params() {
  return {ParamDef::real("local_ratio", 0.5, 0.0, 1.0, "weight of each agent's own reward against the mean one")};
}

SimpleReference::SimpleReference(const ParamValues& params) : local_ratio_(params.get_double("local_ratio")) {}

void SimpleReference::build(World& world) const {
  world.dim_c = 10;
  for (int i = 0; i < kAgents; ++i) world.add_agent("agent_" + std::to_string(i), 0.05, false, /*silent=*/false);
  for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.05, false);
}

int SimpleReference::obs_size(const World& world, int) const {
  return 2 + 2 * world.num_landmarks + 3 + world.dim_c * (world.num_agents - 1);
}

void SimpleReference::reset(World& world, RandomSource& random) {
  // np_random.choice(landmarks) for agent_0, then agent_1, before any position.
  for (int i = 0; i < kAgents; ++i) goal_b_[i] = world.num_agents + static_cast<int>(random.integer_below(kLandmarks));
  place_uniformly(world, 0, world.num_entities(), 1, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
}

void SimpleReference::observe(const World& world, int agent, float* out) const {
  put_vel(out, world, agent);
  for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
  for (double channel : kLandmarkColor[goal_b_[agent] - world.num_agents]) put(out, channel);
  for (int o = 0; o < world.num_agents; ++o) {
    if (o == agent) continue;
    for (int k = 0; k < world.dim_c; ++k) put(out, world.c[static_cast<size_t>(o) * world.dim_c + k]);
  }
}

double SimpleReference::goal_distance(const World& world, int agent) const {
  return distance(world, other_agent(agent), goal_b_[agent]);
}

double SimpleReference::reward(const World& world, int agent) const { return -goal_distance(world, agent); }

double SimpleReference::global_reward(const World& world) const {
  // sum(reward for agents) / len(agents), summed from 0 in agent order.
  double sum = 0;
  for (int i = 0; i < world.num_agents; ++i) sum += reward(world, i);
  return sum / world.num_agents;
}

std::vector<MetricDef> SimpleReference::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kGoalDist,
       {"goal_dist", "mean over agents of the distance between goal_a (the other agent) and goal_b at the last step"}},
      {kGoalsReached, {"goals_reached", "agents within 0.1 of the landmark they must reach at the last step"}},
  });
}

void SimpleReference::update_metrics(const World& world, double* metrics) const {
  double sum = 0;
  metrics[kGoalsReached] = 0;
  for (int i = 0; i < world.num_agents; ++i) {
    const double d = goal_distance(world, i);
    sum += d;
    metrics[kGoalsReached] += d < 0.1;
  }
  metrics[kGoalDist] = sum / world.num_agents;
}

void SimpleReference::save_hidden(nlohmann::json& out) const {
  nlohmann::json goals = nlohmann::json::object();
  for (int i = 0; i < kAgents; ++i) {
    goals["agent_" + std::to_string(i)] = "landmark_" + std::to_string(goal_b_[i] - kAgents);
  }
  out["goals"] = std::move(goals);
}

void SimpleReference::load_hidden(const nlohmann::json& state, const World& world) {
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

}  // namespace covey::mpe
