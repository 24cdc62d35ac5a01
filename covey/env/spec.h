// EnvSpec: everything a learner, a runner or a tool needs to know about an env without running it.
//
// Agents of one role share an AgentGroup: one observation shape, one action space, and buffers
// (and usually a policy) of their own. Agents are ordered group by group: the env's global agent
// order is groups[0].agents, then groups[1].agents, and so on; per-agent arrays that are not per
// group (positions) follow that order.
//
// Observations are float32 arrays of obs_shape per agent; the global state (for centralised
// critics) is a float32 array of state_shape. Rewards are float64 (reference-exact; learners
// narrow them). The metrics are the episode metrics the env reports (collisions, success, ...):
// their value at the step an episode ends is that episode's figure.
//
// A group may also describe an entity set (EntitySpec): per agent up to E entities (itself, its
// allies, opponents, landmarks, ...), each F float32 features, a kind (an index into `kinds`) and
// a 0/1 mask. An entity's features are values the agent's flat observation already holds, so the
// set is another view of what the agent sees, never more; what it cannot see is masked. A masked
// entity's features and kind are 0. Groups without one (E = 0) get no entity buffers at all.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "covey/core/spaces.h"

namespace covey {

struct EntitySpec {
  int64_t max_entities = 0;           // E; 0: the group has no entity set
  std::vector<std::string> features;  // F names, the feature layout ("dx", "dy", "vx", ...)
  std::vector<std::string> kinds;     // entity kinds, indexed by the entity_kind output
  std::string doc;                    // which entity sits in which slot, in one sentence or two
  // Each feature's scale, [F]: that of the observation element it copies (AgentGroup::obs_scale;
  // EntityLayout::spec_with_scales fills it).
  std::vector<float> feature_scale;

  bool enabled() const { return max_entities > 0; }
  int64_t feature_size() const { return static_cast<int64_t>(features.size()); }
};

struct AgentGroup {
  std::string name;
  std::vector<std::string> agents;
  std::vector<int64_t> obs_shape;
  Space action_space;
  // Discrete action spaces only: the env writes a [agents, n] 0/1 mask of legal actions.
  bool has_action_mask = false;
  EntitySpec entities{};  // absent (max_entities 0) unless the env exposes an entity set
  // The typical magnitude of each observation element, [obs_size]: what a perturbation of
  // relative size rho is scaled by (covey robustness: delta ~ U[-rho s, rho s] per element). 0 for
  // an element that is structure rather than a measurement (a mask bit, a kind). Every env
  // declares it (the contract test checks its size and that no value is negative).
  std::vector<float> obs_scale{};

  int64_t num_agents() const { return static_cast<int64_t>(agents.size()); }
  int64_t obs_size() const { return shape_size(obs_shape); }
  // Elements per agent in an action buffer: 1 for Discrete, the Box size otherwise.
  int64_t action_size() const { return action_space.size(); }
  bool has_entities() const { return entities.enabled(); }
};

struct MetricDef {
  std::string name;
  std::string doc;
};

// The metric list of an env that writes its metrics through a named enum (metrics[kCollisions]):
// each definition is given with its enumerator and lands at that index, so a name cannot drift
// from the slot its value is written in. `count` is the enum's last, counting enumerator;
// std::logic_error unless every index below it is given exactly once.
template <class Enum>
std::vector<MetricDef> metrics_by_enum(Enum count, std::initializer_list<std::pair<Enum, MetricDef>> defs) {
  std::vector<MetricDef> metrics(static_cast<size_t>(count));
  std::vector<bool> given(metrics.size(), false);
  for (const auto& [index, def] : defs) {
    const auto i = static_cast<size_t>(index);
    if (i >= metrics.size() || given[i]) throw std::logic_error("metric " + def.name + ": enumerator out of range or repeated");
    metrics[i] = def;
    given[i] = true;
  }
  for (size_t i = 0; i < given.size(); ++i) {
    if (!given[i]) throw std::logic_error("metric enumerator " + std::to_string(i) + " has no definition");
  }
  return metrics;
}

// What makes an episode unsafe, for covey robustness: any of `unsafe_metrics` above 0 at the
// episode's end (a collision, a crash). An env where no such rule makes sense (where collisions
// are the task, as simple_tag's catches) leaves it empty and says why in `doc`.
struct SafetySpec {
  std::vector<std::string> unsafe_metrics;
  std::string doc;
  bool defined() const { return !unsafe_metrics.empty(); }
};

struct EnvSpec {
  std::string name;  // registry name, "mpe/simple_spread"
  std::vector<AgentGroup> groups;
  std::vector<int64_t> state_shape;
  int64_t episode_limit = 0;  // steps after which every agent is truncated
  std::vector<MetricDef> metrics;
  // When > 0 the env writes each agent's position, [num_agents, position_dim] in global agent
  // order (spatial communication topologies use them).
  int64_t position_dim = 0;
  SafetySpec safety{};

  int64_t num_agents() const;
  int64_t state_size() const { return shape_size(state_shape); }
  int64_t num_metrics() const { return static_cast<int64_t>(metrics.size()); }
  std::vector<std::string> agent_names() const;  // global agent order
  // Index of the group holding `agent`, and the agent's index inside it; -1 if there is none.
  int group_of(const std::string& agent, int64_t* index_in_group = nullptr) const;
  int metric_index(const std::string& metric) const;  // -1 if absent
};

// Whether a policy trained on `a` can act in `b`: the same groups, agents, observation shapes
// and action spaces (parameters that change only rewards, starts or metrics keep them).
bool same_agent_interface(const EnvSpec& a, const EnvSpec& b);

}  // namespace covey
