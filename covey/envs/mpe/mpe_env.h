// MpeEnv<Scenario>: the Env for one MPE scenario, doing what PettingZoo's SimpleEnv does.
//
// A Scenario (simple_spread.h, ...) supplies only the world: entities, reset draws, observation
// and reward formulas, episode metrics and its hidden choices (goals) as JSON. MpeEnv turns
// actions into forces, steps the world, casts observations to float32, mixes rewards with
// local_ratio, truncates every agent at max_cycles and fills the EnvSpec: agents form groups by
// their name prefix (adversary_0 -> "adversary"), the global state is every agent's observation
// concatenated in agent order (as SimpleEnv.state()), and positions are agents' p_pos.
//
// reset(seed) draws from FastRandom(seed) by default. With reference_seeding=true it draws from
// NumpyRandom(seed), the generator PettingZoo's reset(seed=seed) hands the scenario, so the
// scenario's draws (in the reference's order) give the very start the reference gives for that
// seed and episodes can be compared one for one. Either way a seed fixes the start.
//
// A Scenario provides:
//   static std::vector<ParamDef> params();            its parameters besides max_cycles etc.
//   explicit Scenario(const ParamValues&);
//   void build(World&) const;                          adds entities, sets dim_c
//   int obs_size(const World&, int agent) const;
//   void reset(World&, RandomSource&);                 the reference's draws, in its order
//   void observe(const World&, int agent, float* out) const;
//   double local_ratio() const;                        < 0: rewards are reward() alone
//   double global_reward(const World&) const;
//   double reward(const World&, int agent) const;
//   std::vector<MetricDef> metrics() const;
//   void update_metrics(const World&, double* metrics) const;   after each step
//   void save_hidden(nlohmann::json&) const;           goal choices, and
//   void load_hidden(const nlohmann::json&, const World&);      InputError on bad input
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/numpy_random.h"
#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/env.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

// Parameters every MPE env has (max_cycles, continuous_actions, reference_seeding).
std::vector<ParamDef> common_params();
// Builds the spec from a finalized world (groups by name prefix, spaces as simple_env.py).
EnvSpec build_spec(const std::string& name, const World& world, bool continuous, int64_t max_cycles,
                   const std::vector<int>& obs_sizes, std::vector<MetricDef> metrics);
// Entities as JSON ({"entities":[{name,p_pos,p_vel,c}...]}) and back; load validates into a copy.
void save_entities(const World& world, nlohmann::json& out);
void load_entities(const nlohmann::json& state, World& world);
// Index of the landmark named `name` in world.names, or InputError naming `field`.
int landmark_index(const World& world, const std::string& name, const std::string& field);

template <class Scenario>
class MpeEnv final : public Env {
 public:
  MpeEnv(const std::string& name, const ParamValues& params)
      : scenario_(params),
        continuous_(params.get_bool("continuous_actions")),
        max_cycles_(params.get_int("max_cycles")),
        reference_seeding_(params.get_bool("reference_seeding")) {
    scenario_.build(world_);
    world_.finalize();
    std::vector<int> obs_sizes;
    for (int i = 0; i < world_.num_agents; ++i) obs_sizes.push_back(scenario_.obs_size(world_, i));
    spec_ = build_spec(name, world_, continuous_, max_cycles_, obs_sizes, scenario_.metrics());
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      for (int64_t j = 0; j < spec_.groups[g].num_agents(); ++j) {
        agent_group_.push_back(static_cast<int>(g));
        agent_index_.push_back(static_cast<int>(j));
      }
    }
  }

  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    if (reference_seeding_) {
      NumpyRandom random(seed);
      scenario_.reset(world_, random);
    } else {
      FastRandom random(seed);
      scenario_.reset(world_, random);
    }
    steps_ = 0;
    for (int64_t m = 0; m < spec_.num_metrics(); ++m) out.metrics[m] = 0.0;
    observe(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    for (int i = 0; i < world_.num_agents; ++i) {
      const GroupActions& ga = actions[agent_group_[i]];
      if (continuous_) {
        world_.set_box_action(i, ga.box + agent_index_[i] * spec_.groups[agent_group_[i]].action_size());
      } else {
        world_.set_discrete_action(i, ga.discrete[agent_index_[i]]);
      }
    }
    world_.step();
    ++steps_;
    observe(out);
    const double ratio = scenario_.local_ratio();
    const double global = ratio >= 0 ? scenario_.global_reward(world_) : 0.0;
    const uint8_t truncated = steps_ >= max_cycles_;
    for (int i = 0; i < world_.num_agents; ++i) {
      const GroupOutputs& g = out.groups[agent_group_[i]];
      const int j = agent_index_[i];
      const double own = scenario_.reward(world_, i);
      g.reward[j] = ratio >= 0 ? global * (1 - ratio) + own * ratio : own;
      g.terminated[j] = 0;
      g.truncated[j] = truncated;
    }
    scenario_.update_metrics(world_, out.metrics);
    *out.episode_end = truncated;
  }

  void observe(const OutputSlot& out) const override {
    float* state = out.state;
    for (int i = 0; i < world_.num_agents; ++i) {
      const GroupOutputs& g = out.groups[agent_group_[i]];
      const int64_t size = spec_.groups[agent_group_[i]].obs_size();
      float* obs = g.obs + agent_index_[i] * size;
      scenario_.observe(world_, i, obs);
      for (int64_t k = 0; k < size; ++k) state[k] = obs[k];
      state += size;
      g.active[agent_index_[i]] = 1;
      if (out.positions) {
        out.positions[2 * i] = static_cast<float>(world_.px[i]);
        out.positions[2 * i + 1] = static_cast<float>(world_.py[i]);
      }
    }
  }

  nlohmann::json save_state() const override {
    nlohmann::json state;
    state["t"] = steps_;
    save_entities(world_, state);
    scenario_.save_hidden(state);
    return state;
  }

  void load_state(const nlohmann::json& state) override {
    // Validate everything into copies first, so a bad file leaves this env as it was.
    World world = world_;
    Scenario scenario = scenario_;
    load_entities(state, world);
    scenario.load_hidden(state, world);
    int64_t steps = 0;
    if (auto* t = json_optional(state, "t")) {
      if (!t->is_number_integer() || t->get<int64_t>() < 0 || t->get<int64_t>() >= max_cycles_) {
        throw InputError("t must be an integer in [0, max_cycles), got " + t->dump());
      }
      steps = t->get<int64_t>();
    }
    world_ = std::move(world);
    scenario_ = std::move(scenario);
    steps_ = steps;
  }

  const World& world() const { return world_; }

 private:
  static const nlohmann::json* json_optional(const nlohmann::json& object, const char* key) {
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  World world_;
  Scenario scenario_;
  EnvSpec spec_;
  bool continuous_;
  int64_t max_cycles_;
  bool reference_seeding_;
  int64_t steps_ = 0;
  std::vector<int> agent_group_, agent_index_;
};

}  // namespace covey::mpe
