// mpe/simple_world_comm (simple_world_comm_v3): simple_tag with food, forests that hide agents,
// and a leader adversary who sees everything and speaks to the other adversaries.
//
// Agents: leadadversary_0, adversary_0..(num_adversaries-2) (size 0.075, accel 3, max speed 1),
// agent_0..(num_good-1) (size 0.045, accel 4, max speed 1.3); all collide; only the leader speaks
// (dim_c 4: Discrete(20) = move + 5 * word, or Box(9)). Landmarks, in order: obstacles landmark_*
// (size 0.2, colliding), food_* (0.03) and forest_* (0.3), fixed.
// Forests: an entity is in forest f when closer to it than the two sizes. Another agent is visible
// when the observer and it share a forest, or neither is in any forest, or the observer is the
// leader; a hidden agent's relative position (and velocity, for a good agent) reads [0, 0].
// Observation, adversaries and leader (34 by default): own p_vel, own p_pos, all landmarks
// relative, other agents relative, good agents' velocities, own in_forest flags (+1 / -1), the
// leader's c. Good agents (28): own p_vel, own p_pos, landmarks relative, other agents relative,
// in_forest flags, other good agents' velocities.
// Rewards: a good agent gets -5 per adversary touching it, -2 * simple_tag's boundary penalty per
// axis, +2 per food within the two sizes, -0.05 * its distance to the nearest food. Every
// adversary gets -0.1 * its distance to the nearest good agent, +5 per touching (good, adversary)
// pair. Reset: agents in [-1, 1]^2, all landmarks in [-0.9, 0.9]^2, then food and forests re-drawn
// (the reference draws them twice, and the second draw stands).
// Metrics, summed over the episode's steps: tags (touching (good, adversary) pairs, the count the
// reference's benchmark_data gives per adversary), food_eaten (touching (good agent, food) pairs,
// the contacts the +2 food reward pays for).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"
#include "covey/envs/mpe/simple_tag.h"

namespace covey::mpe {

class SimpleWorldComm : public ScenarioDefaults {
 public:
  enum Metric { kTags, kFoodEaten, kNumMetrics };

  static std::vector<ParamDef> params() {
    return {
        ParamDef::integer("num_good", 2, 1, kMaxTeam, "number of good agents"),
        ParamDef::integer("num_adversaries", 4, 1, kMaxTeam, "number of adversaries, the leader included"),
        ParamDef::integer("num_obstacles", 1, 0, 64, "number of colliding obstacles"),
        ParamDef::integer("num_food", 2, 1, 64, "number of food landmarks"),
        ParamDef::integer("num_forests", 2, 0, kMaxForests, "number of forests, which hide the agents inside"),
    };
  }

  explicit SimpleWorldComm(const ParamValues& params)
      : num_good_(static_cast<int>(params.get_int("num_good"))),
        num_adversaries_(static_cast<int>(params.get_int("num_adversaries"))),
        num_obstacles_(static_cast<int>(params.get_int("num_obstacles"))),
        num_food_(static_cast<int>(params.get_int("num_food"))),
        num_forests_(static_cast<int>(params.get_int("num_forests"))),
        first_food_(num_adversaries_ + num_good_ + num_obstacles_),
        first_forest_(first_food_ + num_food_) {}

  void build(World& world) const {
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

  // reset_world: good agents (0.45, 0.95, 0.45), adversaries (0.95, 0.45, 0.45), the leader 0.3
  // darker; obstacles (0.25, 0.25, 0.25), food (0.15, 0.15, 0.65), forests (0.6, 0.9, 0.6).
  void colours(const World& world, double* rgb) const {
    for (int e = 0; e < world.num_entities(); ++e) {
      Colour c = e < num_adversaries_ ? Colour{0.95, 0.45, 0.45}
                 : e < world.num_agents ? Colour{0.45, 0.95, 0.45}
                 : e < first_food_ ? Colour{0.25, 0.25, 0.25}
                 : e < first_forest_ ? Colour{0.15, 0.15, 0.65}
                                     : Colour{0.6, 0.9, 0.6};
      if (e == kLeader) c = {c.r - 0.3, c.g - 0.3, c.b - 0.3};
      set_colour(rgb, e, c);
    }
  }

  int obs_size(const World& world, int agent) const {
    const int shared = 4 + 2 * world.num_landmarks + 2 * (world.num_agents - 1) + num_forests_;
    if (agent < num_adversaries_) return shared + 2 * num_good_ + world.dim_c;
    return shared + 2 * (num_good_ - 1);
  }

  void reset(World& world, RandomSource& random) {
    place_uniformly(world, 0, world.num_agents, 1.0, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
    // world.landmarks holds obstacles, food and forests; reset_world draws them all, then draws the
    // food and the forests again.
    place_uniformly(world, world.num_agents, world.num_entities(), 0.9, random);
    place_uniformly(world, first_food_, first_forest_, 0.9, random);
    place_uniformly(world, first_forest_, world.num_entities(), 0.9, random);
  }

  void observe(const World& world, int agent, float* out) const {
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

  // Entities (x, y, vx, vy, inside, c0..c3): self (own p_pos, p_vel; the leader's own c), each
  // obstacle, food and forest (rel; a forest's `inside` is the agent's in_forest flag for it),
  // every other agent in order (rel; good agents' velocities; the leader's c for an adversary).
  // hide_entities masks the agents the observation hides.
  EntityLayout entity_layout(const World& world, int agent) const {
    const int landmarks = world.num_landmarks, agents = world.num_agents, dim_c = world.dim_c;
    const bool adversary = agent < num_adversaries_;
    const int rel = 4 + 2 * landmarks, others_end = rel + 2 * (agents - 1);
    const int forests = adversary ? others_end + 2 * num_good_ : others_end;
    const int good_vel = adversary ? others_end : forests + num_forests_;
    const int leader_c = forests + num_forests_;
    std::vector<std::string> features = {"x", "y", "vx", "vy", "inside"};
    for (int k = 0; k < dim_c; ++k) features.push_back("c" + std::to_string(k));
    EntityLayout layout(1 + landmarks + agents - 1, features, {"self", "landmark", "food", "forest", "ally", "opponent"},
                        "self (absolute position, velocity; the leader's own c), each obstacle, food and forest "
                        "(relative positions; whether the agent is inside the forest), every other agent in order "
                        "(relative positions, good agents' velocities, the leader's c), masked where hidden");
    auto slot = [&](int x, int vx, int inside, int c) {
      std::vector<int32_t> sources(features.size(), -1);
      if (x >= 0) sources[0] = x, sources[1] = x + 1;
      if (vx >= 0) sources[2] = vx, sources[3] = vx + 1;
      sources[4] = inside;
      for (int k = 0; c >= 0 && k < dim_c; ++k) sources[5 + k] = c + k;
      return sources;
    };
    layout.add(0, slot(2, 0, -1, agent == kLeader ? leader_c : -1));
    for (int l = 0; l < landmarks; ++l) {
      const int entity = agents + l;
      const bool forest = entity >= first_forest_;
      const int kind = forest ? 3 : entity >= first_food_ ? 2 : 1;
      layout.add(kind, slot(rel + 2 * l, -1, forest ? forests + (entity - first_forest_) : -1, -1));
    }
    for (int o = 0, index = 0, good = 0; o < agents; ++o) {
      if (o == agent) continue;
      const bool other_adversary = o < num_adversaries_;
      const int kind = other_adversary == adversary ? 4 : 5;
      const int vel = other_adversary ? -1 : good_vel + 2 * good++;
      layout.add(kind, slot(rel + 2 * index++, vel, -1, adversary && o == kLeader ? leader_c : -1));
    }
    return layout;
  }

  // The agents observe() reads as [0, 0] are masked.
  void hide_entities(const World& world, int agent, const EntityLayout& layout, float* features, uint8_t* mask,
                     int32_t* kind) const {
    if (agent == kLeader) return;
    const uint32_t own = forest_mask(world, agent);
    for (int o = 0, index = 0; o < world.num_agents; ++o) {
      if (o == agent) continue;
      const uint32_t other = forest_mask(world, o);
      const bool visible = (own & other) != 0 || (own == 0 && other == 0);
      if (!visible) layout.hide(features, mask, kind, 1 + world.num_landmarks + index);
      ++index;
    }
  }

  double reward(const World& world, int agent) const {
    return agent < num_adversaries_ ? adversary_reward(world, agent) : good_reward(world, agent);
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kTags, {"tags", "touching (good agent, adversary) pairs, summed over the episode's steps"}},
        {kFoodEaten, {"food_eaten", "touching (good agent, food) pairs, summed over the episode's steps"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    metrics[kTags] += tags(world);
    metrics[kFoodEaten] += food_contacts(world);
  }

 private:
  static constexpr int kLeader = 0;
  static constexpr int kMaxForests = 32;  // forest flags live in a 32-bit mask
  static constexpr int kMaxTeam = 64;
  static constexpr int kMaxAgents = 2 * kMaxTeam;  // observe() keeps a visibility flag per agent on the stack
  // Bit f set when `entity` is inside forest f.
  uint32_t forest_mask(const World& world, int entity) const {
    uint32_t mask = 0;
    for (int f = 0; f < num_forests_; ++f) {
      if (is_collision(world, entity, first_forest_ + f)) mask |= uint32_t{1} << f;
    }
    return mask;
  }

  double good_reward(const World& world, int agent) const {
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

  double adversary_reward(const World& world, int agent) const {
    double reward = 0;
    double nearest = distance(world, num_adversaries_, agent);
    for (int g = num_adversaries_ + 1; g < world.num_agents; ++g) nearest = std::min(nearest, distance(world, g, agent));
    reward -= 0.1 * nearest;
    // One += 5 per touching pair, as the reference adds them: (r + 5) + 5 may round unlike r + 10.
    for (int t = tags(world); t > 0; --t) reward += 5;
    return reward;
  }

  int tags(const World& world) const {
    int count = 0;
    for (int g = num_adversaries_; g < world.num_agents; ++g) {
      for (int a = 0; a < num_adversaries_; ++a) count += is_collision(world, g, a);
    }
    return count;
  }

  int food_contacts(const World& world) const {
    int count = 0;
    for (int g = num_adversaries_; g < world.num_agents; ++g) {
      for (int f = first_food_; f < first_forest_; ++f) count += is_collision(world, g, f);
    }
    return count;
  }

  int num_good_, num_adversaries_, num_obstacles_, num_food_, num_forests_;
  // Entity indices of the first food and the first forest (obstacles come first).
  int first_food_, first_forest_;
};

}  // namespace covey::mpe
