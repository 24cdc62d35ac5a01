// MpeEnv<Scenario>: the Env for one MPE scenario, doing what PettingZoo's SimpleEnv does.
//
// A Scenario (simple_spread.h, ...; its interface is MpeScenario in scenario.h) supplies only the
// world: entities, reset draws, observation and reward formulas, episode metrics and its hidden
// choices (goals) as JSON. MpeEnv turns actions into forces, steps the world, casts observations
// to float32, mixes rewards with local_ratio, truncates every agent at max_cycles and fills the
// EnvSpec: agents form groups by their name prefix (adversary_0 -> "adversary"), the global state
// is every agent's observation concatenated in agent order (as SimpleEnv.state()), and positions
// are agents' p_pos. A scenario that defines entity_layout (scenario.h) gives each group an
// entity set, copied from the observation just written (covey/env/entities.h).
//
// reset(seed) draws from FastRandom(seed) by default. With reference_seeding=true it draws from
// NumpyRandom(seed), the generator PettingZoo's reset(seed=seed) hands the scenario, so the
// scenario's draws (in the reference's order) give the very start the reference gives for that
// seed and episodes can be compared one for one. Either way a seed fixes the start.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/numpy_random.h"
#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/env/entities.h"
#include "covey/env/env.h"
#include "covey/envs/mpe/scenario.h"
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
// The episode metrics so far as {"metrics": {name: value}} and back. Loading validates names and
// values; a state without "metrics" (a recorded start) has them all zero.
void save_metrics(const EnvSpec& spec, const std::vector<double>& metrics, nlohmann::json& out);
std::vector<double> load_metrics(const EnvSpec& spec, const nlohmann::json& state);
// Index of the landmark named `name` in world.names, or InputError naming `field`.
int landmark_index(const World& world, const std::string& name, const std::string& field);

template <MpeScenario Scenario>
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
    spec_.safety = Scenario::safety();
    int first = 0;
    for (AgentGroup& g : spec_.groups) {
      group_agents_.push_back(static_cast<int>(g.num_agents()));
      group_obs_size_.push_back(g.obs_size());
      group_action_size_.push_back(g.action_size());
      if constexpr (kHasEntities) {
        // Agents of a group share an observation layout, so its first agent's entity layout is
        // every member's.
        layouts_.push_back(scenario_.entity_layout(world_, first));
        g.entities = layouts_.back().spec_with_scales(g.obs_scale);
      }
      first += static_cast<int>(g.num_agents());
    }
    own_reward_.assign(world_.num_agents, 0.0);
    metrics_.assign(spec_.num_metrics(), 0.0);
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
    std::fill(metrics_.begin(), metrics_.end(), 0.0);
    observe(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    // Agents are ordered group by group, so walking the groups walks the agents.
    int i = 0;
    for (size_t g = 0; g < group_agents_.size(); ++g) {
      if (continuous_) {
        const float* a = actions[g].box;
        for (int j = 0; j < group_agents_[g]; ++j, ++i) world_.set_box_action(i, a + j * group_action_size_[g]);
      } else {
        const int32_t* a = actions[g].discrete;
        for (int j = 0; j < group_agents_[g]; ++j, ++i) world_.set_discrete_action(i, a[j]);
      }
    }
    world_.step();
    ++steps_;
    const double ratio = scenario_.local_ratio();
    double global = 0.0;
    double* own = own_reward_.data();
    if constexpr (kSharedRewardPass) {
      global = scenario_.rewards(world_, own, metrics_.data());
    } else {
      if (ratio >= 0) global = scenario_.global_reward(world_);
      for (int a = 0; a < world_.num_agents; ++a) own[a] = scenario_.reward(world_, a);
      scenario_.update_metrics(world_, metrics_.data());
    }
    observe(out);  // observations, state, positions and the metrics just updated
    const uint8_t truncated = steps_ >= max_cycles_;
    i = 0;
    for (size_t g = 0; g < group_agents_.size(); ++g) {
      const GroupOutputs& go = out.groups[g];
      for (int j = 0; j < group_agents_[g]; ++j, ++i) {
        go.reward[j] = ratio >= 0 ? global * (1 - ratio) + own[i] * ratio : own[i];
        go.terminated[j] = 0;
        go.truncated[j] = truncated;
      }
    }
    *out.episode_end = truncated;
  }

  void observe(const OutputSlot& out) const override {
    float* state = out.state;
    int i = 0;
    for (size_t g = 0; g < group_agents_.size(); ++g) {
      const GroupOutputs& go = out.groups[g];
      const int64_t size = group_obs_size_[g];
      for (int j = 0; j < group_agents_[g]; ++j, ++i) {
        scenario_.observe(world_, i, go.obs + j * size);
        go.active[j] = 1;
      }
      // The state is every agent's observation in agent order: the groups' blocks concatenated.
      std::memcpy(state, go.obs, group_agents_[g] * size * sizeof(float));
      state += group_agents_[g] * size;
      if constexpr (kHasEntities) {
        if (go.entities) {
          layouts_[g].write_group(go, group_agents_[g], size);
          if constexpr (kHidesEntities) {
            const EntitySpec& e = layouts_[g].spec();
            for (int j = 0; j < group_agents_[g]; ++j) {
              scenario_.hide_entities(world_, i - group_agents_[g] + j, layouts_[g],
                                      go.entities + j * e.max_entities * e.feature_size(),
                                      go.entity_mask + j * e.max_entities, go.entity_kind + j * e.max_entities);
            }
          }
        }
      }
    }
    std::copy(metrics_.begin(), metrics_.end(), out.metrics);
    if (out.positions) {
      for (int a = 0; a < world_.num_agents; ++a) {
        out.positions[2 * a] = static_cast<float>(world_.px[a]);
        out.positions[2 * a + 1] = static_cast<float>(world_.py[a]);
      }
    }
  }

  nlohmann::json save_state() const override {
    nlohmann::json state;
    state["t"] = steps_;
    save_entities(world_, state);
    scenario_.save_hidden(state);
    save_metrics(spec_, metrics_, state);
    return state;
  }

  void load_state(const nlohmann::json& state) override {
    // Validate everything into copies first, so a bad file leaves this env as it was.
    World world = world_;
    Scenario scenario = scenario_;
    load_entities(state, world);
    scenario.load_hidden(state, world);
    std::vector<double> metrics = load_metrics(spec_, state);
    int64_t steps = 0;
    if (auto* t = json_optional(state, "t")) {
      if (!t->is_number_integer() || t->get<int64_t>() < 0 || t->get<int64_t>() >= max_cycles_) {
        throw InputError("t must be an integer in [0, max_cycles), got " + t->dump());
      }
      steps = t->get<int64_t>();
    }
    world_ = std::move(world);
    scenario_ = std::move(scenario);
    metrics_ = std::move(metrics);
    steps_ = steps;
  }

  // What covey/envs/mpe/draw.js draws: per entity its name, whether it is an agent, position,
  // size, the reference's colour and, for a speaking agent, its communication state c; the
  // action kind decides how a message reads (simple_env.py: a letter, or the numbers).
  nlohmann::json frame() const override {
    std::vector<double> rgb(3 * static_cast<size_t>(world_.num_entities()));
    scenario_.colours(world_, rgb.data());
    nlohmann::json entities = nlohmann::json::array();
    for (int i = 0; i < world_.num_entities(); ++i) {
      nlohmann::json e = {{"name", world_.names[i]},
                          {"agent", i < world_.num_agents},
                          {"p_pos", {world_.px[i], world_.py[i]}},
                          {"size", world_.size[i]},
                          {"color", {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]}}};
      if (i < world_.num_agents && !world_.silent[i]) {
        const double* c = &world_.c[static_cast<size_t>(i) * world_.dim_c];
        e["c"] = std::vector<double>(c, c + world_.dim_c);
      }
      entities.push_back(std::move(e));
    }
    return {{"t", steps_}, {"continuous_actions", continuous_}, {"entities", std::move(entities)}};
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
  // Scenarios that define rewards() compute every agent's own reward, the global reward and the
  // metrics in one pass sharing distances; the others are asked term by term.
  static constexpr bool kSharedRewardPass = requires(const Scenario& s, const World& w, double* p) {
    { s.rewards(w, p, p) } -> std::convertible_to<double>;
  };

  // Scenarios that define entity_layout expose an entity set; those that also define
  // hide_entities mask what an agent's observation does not show it at this step.
  static constexpr bool kHasEntities = requires(const Scenario& s, const World& w) {
    { s.entity_layout(w, 0) } -> std::same_as<EntityLayout>;
  };
  static constexpr bool kHidesEntities =
      requires(const Scenario& s, const World& w, const EntityLayout& l, float* f, uint8_t* m, int32_t* k) {
        s.hide_entities(w, 0, l, f, m, k);
      };
  std::vector<EntityLayout> layouts_;  // per group, when kHasEntities

  std::vector<int> group_agents_;
  std::vector<int64_t> group_obs_size_, group_action_size_;
  std::vector<double> own_reward_;  // [agents] scratch
  std::vector<double> metrics_;     // the episode's metrics so far: part of the state
};

}  // namespace covey::mpe
