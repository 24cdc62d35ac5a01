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

#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

class SimpleCrypto {
 public:
  enum Metric { kBobDecoded, kEveDecoded, kBobError, kEveError, kNumMetrics };

  static std::vector<ParamDef> params() { return {}; }
  explicit SimpleCrypto(const ParamValues&) {}
  void build(World& world) const;
  int obs_size(const World& world, int agent) const;
  void reset(World& world, RandomSource& random);
  void observe(const World& world, int agent, float* out) const;
  double local_ratio() const { return -1; }
  double global_reward(const World&) const { return 0; }
  double reward(const World& world, int agent) const;
  std::vector<MetricDef> metrics() const;
  void update_metrics(const World& world, double* metrics) const;
  void save_hidden(nlohmann::json& out) const;
  void load_hidden(const nlohmann::json& state, const World& world);

 private:
  // |c_agent - goal colour|^2, summed over the word in order as np.sum does.
  double squared_error(const World& world, int agent) const;
  bool decoded(const World& world, int agent) const;
  int goal_ = 0;  // landmark number (0 or 1): the message is its colour e_goal
  int key_ = 0;   // landmark number whose colour is the key
};

}  // namespace covey::mpe
