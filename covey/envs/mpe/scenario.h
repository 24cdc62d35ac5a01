// An MPE scenario: the world of one task and nothing else. Its entities, the reference's reset
// draws, its observation and reward formulas, its episode metrics and its hidden choices (goals);
// MpeEnv<S> (mpe_env.h) turns actions into forces, steps the world and fills the Env's outputs.
//
// MpeScenario is the interface, declared once and checked where MpeEnv is instantiated; a
// scenario is one header, a class holding its world and defining what the concept names (inheriting
// ScenarioDefaults for the parts it does not need). It may also define
//   double rewards(const World&, double* own, double* metrics) const;
// one pass doing what global_reward (its return value), reward of every agent (into
// own[agents]) and update_metrics do, bit for bit, sharing distances; MpeEnv steps with it
// instead of them when it exists. And it may define
//   EntityLayout entity_layout(const World&, int agent) const;
// agent's entity set as slices of its observation (covey/env/entities.h; all agents of a group
// share it), plus, where visibility changes from step to step,
//   void hide_entities(const World&, int agent, const EntityLayout&, float* features,
//                      uint8_t* mask, int32_t* kind) const;
// which masks (EntityLayout::hide) the entities the agent's observation does not show it now.
#pragma once

#include <concepts>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/entities.h"
#include "covey/env/spec.h"
#include "covey/envs/mpe/common.h"
#include "covey/envs/mpe/landmark_choice.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

template <class S>
concept MpeScenario = requires(S& s, const S& cs, World& w, const World& cw, RandomSource& random, float* obs,
                               double* values, nlohmann::json& out, const nlohmann::json& in, const ParamValues& p) {
  // Its parameters besides MPE's own (max_cycles, continuous_actions, reference_seeding).
  { S::params() } -> std::same_as<std::vector<ParamDef>>;
  S(p);
  // Adds the entities, agents first, and sets dim_c.
  cs.build(w);
  { cs.obs_size(cw, 0) } -> std::same_as<int>;
  // The reference's reset draws, in its order.
  s.reset(w, random);
  // Agent i's observation, obs_size floats.
  cs.observe(cw, 0, obs);
  // Rewards are (1 - local_ratio) * global_reward + local_ratio * reward; < 0: reward alone.
  { cs.local_ratio() } -> std::same_as<double>;
  { cs.global_reward(cw) } -> std::same_as<double>;
  { cs.reward(cw, 0) } -> std::same_as<double>;
  // metrics_by_enum over the scenario's enum Metric, which update_metrics writes by name after
  // each step.
  { S::metrics() } -> std::same_as<std::vector<MetricDef>>;
  cs.update_metrics(cw, values);
  // The colour the reference renders each entity with (reset_world's entity.color, RGB in [0, 1];
  // a 4-channel colour drops its fourth, as pygame's opaque surface does), [entities, 3].
  cs.colours(cw, values);
  // What makes an episode unsafe (ScenarioDefaults: nothing).
  { S::safety() } -> std::same_as<SafetySpec>;
  // Hidden choices (a goal landmark, by name) into a saved state, and back: InputError naming
  // the field on bad input, the scenario unchanged.
  cs.save_hidden(out);
  s.load_hidden(in, cw);
};

// What a scenario without these parts inherits: no parameters of its own, rewards that are each
// agent's own alone, and no hidden choices.
struct ScenarioDefaults {
  static std::vector<ParamDef> params() { return {}; }
  // covey robustness's safety rule (covey/env/spec.h): none unless the scenario gives one.
  static SafetySpec safety() {
    return {{}, "none: this task's contacts are its purpose (catches, pushes) or carry no cost"};
  }
  double local_ratio() const { return -1; }
  double global_reward(const World&) const { return 0; }
  void save_hidden(nlohmann::json&) const {}
  void load_hidden(const nlohmann::json&, const World&) {}
};

}  // namespace covey::mpe
