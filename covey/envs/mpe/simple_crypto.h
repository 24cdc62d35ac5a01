// mpe/simple_crypto (simple_crypto_v3): alice sends a one-of-two message to bob over a channel
// that eve also hears; alice and bob share a key that eve lacks.
//
// Agents, in the reference's order: eve_0 (adversary), bob_0 (listener), alice_0 (speaker); all
// immovable and speaking (dim_c 4), so actions are Discrete(4) (a one-hot word) or Box(4) (raw
// word). Landmarks landmark_0, landmark_1 only carry "colours", the one-hot 4-vectors e0 and e1.
// At reset the goal (the message) is drawn, then the key, then positions (unused by any formula).
// Observations: alice (8) goal colour, key; bob (8) key, alice's c; eve (4) alice's c.
// Rewards (an all-zero c counts as not having answered and adds nothing): eve gets
// -|c_eve - goal|^2; alice and bob both get |c_eve - goal|^2 - |c_bob - goal|^2.
// Hidden state: "goal" and "key" (landmark names: whose colour is the message, whose the key).
// Metrics, at the last step: bob_decoded, eve_decoded (1 when that agent's c has its strictly
// largest component at the goal's index, i.e. it guessed the message), bob_error, eve_error
// (|c - goal colour|^2, from the pair (c, goal colour) the reference's benchmark_data returns).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "covey/envs/mpe/scenario.h"

namespace covey::mpe {

class SimpleCrypto : public ScenarioDefaults {
 public:
  enum Metric { kBobDecoded, kEveDecoded, kBobError, kEveError, kNumMetrics };

  explicit SimpleCrypto(const ParamValues&) {}

  void build(World& world) const {
    world.dim_c = 4;
    for (const char* name : {"eve_0", "bob_0", "alice_0"}) {
      world.add_agent(name, 0.05, /*collides=*/false, /*is_silent=*/false, /*is_movable=*/false);
    }
    for (int i = 0; i < kLandmarks; ++i) world.add_landmark("landmark_" + std::to_string(i), 0.05, false);
  }

  // reset_world: eve (0.75, 0.25, 0.25), alice (0.25, 0.25, 0.25), bob (agents[1]) the goal's
  // colour; landmark k the one-hot e_k, whose first three channels pygame draws.
  void colours(const World& world, double* rgb) const {
    auto one_hot = [](int k) { return Colour{k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0}; };
    set_colour(rgb, kEve, {0.75, 0.25, 0.25});
    set_colour(rgb, 1, one_hot(goal_));
    set_colour(rgb, 2, {0.25, 0.25, 0.25});
    for (int l = 0; l < world.num_landmarks; ++l) set_colour(rgb, world.num_agents + l, one_hot(l));
  }

  int obs_size(const World& world, int agent) const {
    return agent == kEve ? world.dim_c : 2 * world.dim_c;
  }

  void reset(World& world, RandomSource& random) {
    // np_random.choice(landmarks) for the goal, then for the key, then the positions.
    goal_ = static_cast<int>(random.integer_below(kLandmarks));
    key_ = static_cast<int>(random.integer_below(kLandmarks));
    place_uniformly(world, 0, world.num_entities(), 1, random);
    std::fill(world.c.begin(), world.c.end(), 0.0);
  }

  void observe(const World& world, int agent, float* out) const {
    if (agent == kAlice) {
      put_one_hot(out, goal_, world.dim_c);
      put_one_hot(out, key_, world.dim_c);
      return;
    }
    if (agent == kBob) put_one_hot(out, key_, world.dim_c);
    const double* alice = word(world, kAlice);
    for (int k = 0; k < world.dim_c; ++k) put(out, alice[k]);
  }

  double reward(const World& world, int agent) const {
    if (agent == kEve) {
      double reward = 0;
      if (!silent_word(world, kEve)) reward -= squared_error(world, kEve);
      return reward;
    }
    // agent_reward: good_rew over the good listeners (bob), adv_rew over adversaries (eve), then
    // adv_rew + good_rew in that order.
    double good = 0, adversary = 0;
    if (!silent_word(world, kBob)) good -= squared_error(world, kBob);
    if (!silent_word(world, kEve)) adversary += squared_error(world, kEve);
    return adversary + good;
  }

  // Entities (v0..v3): alice: the goal (its colour), the key; bob: the key, alice (her c); eve:
  // alice (her c).
  EntityLayout entity_layout(const World&, int agent) const {
    const std::vector<std::string> v = {"v0", "v1", "v2", "v3"};
    if (agent == kAlice) {
      EntityLayout layout(2, v, {"goal", "key"}, "the goal's colour, the key");
      layout.add(0, {0, 1, 2, 3});
      layout.add(1, {4, 5, 6, 7});
      return layout;
    }
    if (agent == kBob) {
      EntityLayout layout(2, v, {"key", "ally"}, "the key, alice's c");
      layout.add(0, {0, 1, 2, 3});
      layout.add(1, {4, 5, 6, 7});
      return layout;
    }
    EntityLayout layout(1, v, {"opponent"}, "alice's c");
    layout.add(0, {0, 1, 2, 3});
    return layout;
  }

  static std::vector<MetricDef> metrics() {
    return metrics_by_enum(kNumMetrics, {
        {kBobDecoded,
         {"bob_decoded", "1 when bob's word has its strictly largest entry at the message's index at the last step"}},
        {kEveDecoded,
         {"eve_decoded", "1 when eve's word has its strictly largest entry at the message's index at the last step"}},
        {kBobError, {"bob_error", "squared distance between bob's word and the message at the last step"}},
        {kEveError, {"eve_error", "squared distance between eve's word and the message at the last step"}},
    });
  }

  void update_metrics(const World& world, double* metrics) const {
    metrics[kBobDecoded] = decoded(world, kBob);
    metrics[kEveDecoded] = decoded(world, kEve);
    metrics[kBobError] = squared_error(world, kBob);
    metrics[kEveError] = squared_error(world, kEve);
  }

  void save_hidden(nlohmann::json& out) const {
    out["goal"] = "landmark_" + std::to_string(goal_);
    out["key"] = "landmark_" + std::to_string(key_);
  }

  void load_hidden(const nlohmann::json& state, const World& world) {
    const int goal = load_landmark_choice(state, "goal", "goal", world) - world.num_agents;
    const int key = load_landmark_choice(state, "key", "key", world) - world.num_agents;
    goal_ = goal;
    key_ = key;
  }

 private:
  // Agent indices in the reference's order.
  static constexpr int kEve = 0;
  static constexpr int kBob = 1;
  static constexpr int kAlice = 2;
  static constexpr int kLandmarks = 2;

  // Landmark k's colour is the one-hot vector e_k of length dim_c.
  static void put_one_hot(float*& out, int hot, int size) {
    for (int k = 0; k < size; ++k) put(out, k == hot ? 1.0 : 0.0);
  }

  static const double* word(const World& world, int agent) { return &world.c[static_cast<size_t>(agent) * world.dim_c]; }

  // (c == zeros).all(): the agent said nothing, so the reference skips its term.
  static bool silent_word(const World& world, int agent) {
    const double* c = word(world, agent);
    return std::all_of(c, c + world.dim_c, [](double v) { return v == 0.0; });
  }

  // |c_agent - goal colour|^2, summed over the word in order as np.sum does.
  double squared_error(const World& world, int agent) const {
    const double* c = word(world, agent);
    double sum = 0;
    for (int k = 0; k < world.dim_c; ++k) {
      const double d = c[k] - (k == goal_ ? 1.0 : 0.0);
      sum += d * d;
    }
    return sum;
  }

  bool decoded(const World& world, int agent) const {
    const double* c = word(world, agent);
    for (int k = 0; k < world.dim_c; ++k) {
      if (k != goal_ && !(c[goal_] > c[k])) return false;
    }
    return true;
  }

  int goal_ = 0;  // landmark number (0 or 1): the message is its colour e_goal
  int key_ = 0;   // landmark number whose colour is the key
};

}  // namespace covey::mpe
