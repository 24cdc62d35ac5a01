#include "covey/env/env.h"

#include <nlohmann/json.hpp>

namespace covey {

nlohmann::json Env::step_facts() const { return nlohmann::json::object(); }

nlohmann::json Env::frame() const { return save_state(); }

EnvOutputs::EnvOutputs(const EnvSpec& spec, bool entities) {
  groups.resize(spec.groups.size());
  slot.groups.resize(spec.groups.size());
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    const auto n = static_cast<size_t>(group.num_agents());
    Group& b = groups[g];
    b.obs.assign(n * group.obs_size(), 0.0f);
    b.reward.assign(n, 0.0);
    b.terminated.assign(n, 0);
    b.truncated.assign(n, 0);
    b.active.assign(n, 0);
    if (group.has_action_mask) b.action_mask.assign(n * group.action_space.n(), 0);
    slot.groups[g] = {b.obs.data(), b.reward.data(), b.terminated.data(), b.truncated.data(), b.active.data(),
                      group.has_action_mask ? b.action_mask.data() : nullptr};
    if (entities && group.has_entities()) {
      const auto e = static_cast<size_t>(group.entities.max_entities);
      b.entities.assign(n * e * group.entities.feature_size(), 0.0f);
      b.entity_mask.assign(n * e, 0);
      b.entity_kind.assign(n * e, 0);
      slot.groups[g].entities = b.entities.data();
      slot.groups[g].entity_mask = b.entity_mask.data();
      slot.groups[g].entity_kind = b.entity_kind.data();
    }
  }
  state.assign(spec.state_size(), 0.0f);
  metrics.assign(spec.num_metrics(), 0.0);
  positions.assign(spec.num_agents() * spec.position_dim, 0.0f);
  slot.state = state.data();
  slot.metrics = metrics.data();
  slot.positions = spec.position_dim > 0 ? positions.data() : nullptr;
  slot.episode_end = &episode_end;
}

EnvActions::EnvActions(const EnvSpec& spec)
    : discrete(spec.groups.size()), box(spec.groups.size()), slot(spec.groups.size()) {
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    if (group.action_space.is_discrete()) {
      discrete[g].assign(group.num_agents(), 0);
      slot[g].discrete = discrete[g].data();
    } else {
      box[g].assign(group.num_agents() * group.action_size(), 0.0f);
      slot[g].box = box[g].data();
    }
  }
}

}  // namespace covey
