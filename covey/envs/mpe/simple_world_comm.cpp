#include "covey/envs/mpe/simple_world_comm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/simple_tag.h"

namespace covey::mpe {

namespace {
constexpr int kLeader = 0;
constexpr int kMaxForests = 32;  // forest flags live in a 32-bit mask
constexpr int kMaxTeam = 64;
constexpr int kMaxAgents = 2 * kMaxTeam;  // observe() keeps a visibility flag per agent on the stack

}  // namespace

std::vector<ParamDef> SimpleWorldComm::params() {
  return {
      ParamDef::integer("num_good", 2, 1, kMaxTeam, "number of good agents"),
      ParamDef::integer("num_adversaries", 4, 1, kMaxTeam, "number of adversaries, the leader included"),
      ParamDef::integer("num_obstacles", 1, 0, 64, "number of colliding obstacles"),
      ParamDef::integer("num_food", 2, 1, 64, "number of food landmarks"),
      ParamDef::integer("num_forests", 2, 0, kMaxForests, "number of forests, which hide the agents inside"),
  };
}

SimpleWorldComm::SimpleWorldComm(const ParamValues& params)
    : num_good_(static_cast<int>(params.get_int("num_good"))),
      num_adversaries_(static_cast<int>(params.get_int("num_adversaries"))),
      num_obstacles_(static_cast<int>(params.get_int("num_obstacles"))),
      num_food_(static_cast<int>(params.get_int("num_food"))),
      num_forests_(static_cast<int>(params.get_int("num_forests"))),
      first_food_(num_adversaries_ + num_good_ + num_obstacles_),
      first_forest_(first_food_ + num_food_) {}

void SimpleWorldComm::build(World& world) const {
  world.dim_c = 4;
  for (int i = 0; i < num_adversaries_; ++i) {
    const std::string name = i == kLeader ? "leadadversary_0" : "adversary_" + std::to_string(i - 1);
    world.add_agent(name, 0.075, true, /*is_silent=*/i != kLeader, true, 3.0, 1.0);
  }
  for (int i = 0; i < num_good_; ++i) world.add_agent("agent_" + std::to_string(i), 0.045, true, true, true, 4.0, 1.3);
  for (int i = 0; i < num_obstacles_; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.2, true);
  for (int i = 0; i < num_food_; ++i) world.add_landmark("food_" + std::to_string(i), 0.03, false);
  for (int i = 0; i < num_forests_; ++i) world.add_landmark("forest_" + std::to_string(i), 0.3, false);
}

int SimpleWorldComm::obs_size(const World& world, int agent) const {
  const int shared = 4 + 2 * world.num_landmarks + 2 * (world.num_agents - 1) + num_forests_;
  if (agent < num_adversaries_) return shared + 2 * num_good_ + world.dim_c;
  return shared + 2 * (num_good_ - 1);
}

void SimpleWorldComm::reset(World& world, RandomSource& random) {
  place_uniformly(world, 0, world.num_agents, 1.0, random);
  std::fill(world.c.begin(), world.c.end(), 0.0);
  // world.landmarks holds obstacles, food and forests; reset_world draws them all, then draws the
  // food and the forests again.
  place_uniformly(world, world.num_agents, world.num_entities(), 0.9, random);
  place_uniformly(world, first_food_, first_forest_, 0.9, random);
  place_uniformly(world, first_forest_, world.num_entities(), 0.9, random);
}

uint32_t SimpleWorldComm::forest_mask(const World& world, int entity) const {
  uint32_t mask = 0;
  for (int f = 0; f < num_forests_; ++f) {
    if (is_collision(world, entity, first_forest_ + f)) mask |= uint32_t{1} << f;
  }
  return mask;
}

void SimpleWorldComm::observe(const World& world, int agent, float* out) const {
  const bool adversary = agent < num_adversaries_;
  const uint32_t own = forest_mask(world, agent);
  put_vel(out, world, agent);
  put_pos(out, world, agent);
  for (int l = world.num_agents; l < world.num_entities(); ++l) put_rel(out, world, l, agent);
  // Visibility of each other agent, in agent order; the good ones' velocities come later.
  std::array<uint8_t, kMaxAgents> visible{};
  for (int o = 0; o < world.num_agents; ++o) {
    if (o == agent) continue;
    const uint32_t other = forest_mask(world, o);
    visible[o] = (own & other) != 0 || (own == 0 && other == 0) || agent == kLeader;
  }
  auto is_visible = [&](int o) { return visible[o] != 0; };
  for (int o = 0; o < world.num_agents; ++o) {
    if (o == agent) continue;
    if (is_visible(o)) {
      put_rel(out, world, o, agent);
    } else {
      put(out, 0.0);
      put(out, 0.0);
    }
  }
  auto put_good_velocities = [&] {
    for (int o = num_adversaries_; o < world.num_agents; ++o) {
      if (o == agent) continue;
      if (is_visible(o)) {
        put_vel(out, world, o);
      } else {
        put(out, 0.0);
        put(out, 0.0);
      }
    }
  };
  auto put_in_forest = [&] {
    for (int f = 0; f < num_forests_; ++f) put(out, ((own >> f) & 1) != 0 ? 1.0 : -1.0);
  };
  if (adversary) {
    put_good_velocities();
    put_in_forest();
    for (int k = 0; k < world.dim_c; ++k) put(out, world.c[static_cast<size_t>(kLeader) * world.dim_c + k]);
  } else {
    put_in_forest();
    put_good_velocities();
  }
}

double SimpleWorldComm::good_reward(const World& world, int agent) const {
  double reward = 0;
  for (int a = 0; a < num_adversaries_; ++a) {
    if (is_collision(world, a, agent)) reward -= 5;
  }
  reward -= 2 * boundary_penalty(std::abs(world.px[agent]));
  reward -= 2 * boundary_penalty(std::abs(world.py[agent]));
  for (int f = first_food_; f < first_forest_; ++f) {
    if (is_collision(world, agent, f)) reward += 2;
  }
  double nearest = distance(world, first_food_, agent);
  for (int f = first_food_ + 1; f < first_forest_; ++f) nearest = std::min(nearest, distance(world, f, agent));
  reward -= 0.05 * nearest;
  return reward;
}

double SimpleWorldComm::adversary_reward(const World& world, int agent) const {
  double reward = 0;
  double nearest = distance(world, num_adversaries_, agent);
  for (int g = num_adversaries_ + 1; g < world.num_agents; ++g) nearest = std::min(nearest, distance(world, g, agent));
  reward -= 0.1 * nearest;
  // One += 5 per touching pair, as the reference adds them: (r + 5) + 5 may round unlike r + 10.
  for (int t = tags(world); t > 0; --t) reward += 5;
  return reward;
}

double SimpleWorldComm::reward(const World& world, int agent) const {
  return agent < num_adversaries_ ? adversary_reward(world, agent) : good_reward(world, agent);
}

int SimpleWorldComm::tags(const World& world) const {
  int count = 0;
  for (int g = num_adversaries_; g < world.num_agents; ++g) {
    for (int a = 0; a < num_adversaries_; ++a) count += is_collision(world, g, a);
  }
  return count;
}

int SimpleWorldComm::food_contacts(const World& world) const {
  int count = 0;
  for (int g = num_adversaries_; g < world.num_agents; ++g) {
    for (int f = first_food_; f < first_forest_; ++f) count += is_collision(world, g, f);
  }
  return count;
}

std::vector<MetricDef> SimpleWorldComm::metrics() const {
  return metrics_by_enum(kNumMetrics, {
      {kTags, {"tags", "touching (good agent, adversary) pairs, summed over the episode's steps"}},
      {kFoodEaten, {"food_eaten", "touching (good agent, food) pairs, summed over the episode's steps"}},
  });
}

void SimpleWorldComm::update_metrics(const World& world, double* metrics) const {
  metrics[kTags] += tags(world);
  metrics[kFoodEaten] += food_contacts(world);
}

}  // namespace covey::mpe
