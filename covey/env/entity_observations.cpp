#include "covey/env/entity_observations.h"

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"

namespace covey {

std::vector<ParamDef> entity_observation_params() {
  return {ParamDef::choice("observation", "flat", {"flat", "entities"},
                           "what a group with an entity set observes: its flat observation, or the entity set "
                           "packed as [E, F + 2] (features, mask, kind) for set encoders")};
}

namespace {

class EntityObservationEnv final : public Env {
 public:
  explicit EntityObservationEnv(std::unique_ptr<Env> inner) : inner_(std::move(inner)) {
    spec_ = inner_->spec();
    bool any = false;
    for (auto& g : spec_.groups) {
      if (!g.has_entities()) continue;
      g.obs_shape = {g.entities.max_entities, g.entities.feature_size() + kEntityExtraColumns};
      // Each row: its features' scales, 0 for the mask and the kind (structure).
      g.obs_scale.clear();
      for (int64_t e = 0; e < g.entities.max_entities; ++e) {
        g.obs_scale.insert(g.obs_scale.end(), g.entities.feature_scale.begin(), g.entities.feature_scale.end());
        g.obs_scale.insert(g.obs_scale.end(), static_cast<size_t>(kEntityExtraColumns), 0.0f);
      }
      any = true;
    }
    if (!any) {
      throw InputError("observation=entities: " + spec_.name + " has no entity set in any group; use observation=flat");
    }
    const EnvSpec& in = inner_->spec();
    groups_.resize(in.groups.size());
    inner_slot_.groups.resize(in.groups.size());
    for (size_t g = 0; g < in.groups.size(); ++g) {
      const AgentGroup& group = in.groups[g];
      if (!group.has_entities()) continue;
      const auto n = static_cast<size_t>(group.num_agents()), e = static_cast<size_t>(group.entities.max_entities);
      Scratch& s = groups_[g];
      s.obs.assign(n * group.obs_size(), 0.0f);
      s.entities.assign(n * e * group.entities.feature_size(), 0.0f);
      s.mask.assign(n * e, 0);
      s.kind.assign(n * e, 0);
    }
  }

  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    inner_->reset(seed, inner_slot(out));
    pack(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    inner_->step(actions, inner_slot(out));
    pack(out);
  }

  void observe(const OutputSlot& out) const override {
    inner_->observe(inner_slot(out));
    pack(out);
  }

  nlohmann::json save_state() const override { return inner_->save_state(); }
  void load_state(const nlohmann::json& state) override { inner_->load_state(state); }
  nlohmann::json step_facts() const override { return inner_->step_facts(); }
  nlohmann::json frame() const override { return inner_->frame(); }

 private:
  struct Scratch {
    std::vector<float> obs, entities;  // the inner env's flat observation; entities nobody else asked for
    std::vector<uint8_t> mask;
    std::vector<int32_t> kind;
  };

  // The consumer's slot with each entity group's flat observation redirected to our scratch and
  // its entities written where the consumer wants them, or into our scratch. No allocation: the
  // slot's vector keeps its size.
  const OutputSlot& inner_slot(const OutputSlot& out) const {
    inner_slot_.state = out.state;
    inner_slot_.metrics = out.metrics;
    inner_slot_.positions = out.positions;
    inner_slot_.episode_end = out.episode_end;
    for (size_t g = 0; g < out.groups.size(); ++g) {
      GroupOutputs& slot = inner_slot_.groups[g];
      slot = out.groups[g];
      if (!spec_.groups[g].has_entities()) continue;
      Scratch& s = groups_[g];
      slot.obs = s.obs.data();
      if (!slot.entities) {
        slot.entities = s.entities.data();
        slot.entity_mask = s.mask.data();
        slot.entity_kind = s.kind.data();
      }
    }
    return inner_slot_;
  }

  void pack(const OutputSlot& out) const {
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      const AgentGroup& group = spec_.groups[g];
      if (!group.has_entities()) continue;
      const GroupOutputs& from = inner_slot_.groups[g];
      const int64_t slots = group.num_agents() * group.entities.max_entities, f = group.entities.feature_size();
      float* row = out.groups[g].obs;
      for (int64_t k = 0; k < slots; ++k, row += f + kEntityExtraColumns) {
        std::copy(from.entities + k * f, from.entities + (k + 1) * f, row);
        row[f + kEntityMaskColumn] = from.entity_mask[k];
        row[f + kEntityKindColumn] = static_cast<float>(from.entity_kind[k]);
      }
    }
  }

  std::unique_ptr<Env> inner_;
  EnvSpec spec_;
  mutable std::vector<Scratch> groups_;
  mutable OutputSlot inner_slot_;
};

}  // namespace

std::unique_ptr<Env> with_entity_observations(std::unique_ptr<Env> env, const ParamValues& params) {
  if (params.get_choice("observation") == "flat") return env;
  return std::make_unique<EntityObservationEnv>(std::move(env));
}

namespace {
// Inside observation sharing (order 100): what an agent senses comes before what it sends.
const EnvWrapperRegistrar registered({"entity_observations", 50, entity_observation_params(), with_entity_observations});
}  // namespace

}  // namespace covey
