// Env: one simulated world, written by an env author; everything else is the framework's job.
//
// Contract:
//  - The env writes its outputs into an OutputSlot it is handed: views into buffers someone else
//    owns (a VectorEnv's batch slot, or a tool's local arrays). It never allocates them and never
//    keeps the pointers beyond the call.
//  - reset(seed, out) starts an episode: writes observations, the global state, active masks,
//    action masks, positions, and zeroes the episode metrics. It does not touch rewards or the
//    terminated/truncated flags (so a same-step auto-reset keeps the last step's). The seed alone
//    fixes the start.
//  - step(actions, out) advances one step. Actions are already validated against the spec (a
//    discrete action is in range and legal; a Box action is finite and inside its bounds). It
//    writes everything reset writes plus rewards, terminated (the task ended: do not bootstrap),
//    truncated (time limit: bootstrap from the observation), the episode metrics so far, and
//    *episode_end (the episode is over: reset before stepping again).
//  - An inactive agent slot (active == 0) has a zero observation, zero reward, its flags false,
//    and its action ignored. Every agent, active or not, has at least one legal action.
//  - An agent may end while the episode goes on (terminated, or truncated by its own time limit):
//    at that step it is shown active with its final observation, reward and flag; its later
//    actions are ignored; its slot is inactive, or shows a new agent, from the next step on
//    (VectorEnv derives who acts from this: covey/env/vector_env.h).
//  - A group with an entity set (AgentGroup::entities) has entity outputs, which reset, step and
//    observe write wherever they are given (non-null) and skip where they are not: a consumer
//    that does not read entities does not pay for them. An inactive agent's entities are all zero.
//  - save_state() captures the full world as JSON, the episode metrics so far and the step count
//    included (so a state loaded mid-episode carries on the same episode); load_state() validates
//    and restores it (throws InputError naming the bad field and leaves the env unchanged);
//    observe() writes the outputs reset would write (metrics too), for the current state.
//  - Stepping allocates nothing, builds no strings and makes no per-agent virtual calls.
//  - Tools that print episodes (covey replay) may ask for more: observe_f64() gives a group's
//    observations in the double precision an env computes them in, when its reference's are
//    float64 (CACC; MPE's are float32 by definition and say no), and step_facts() names facts of
//    the last step beyond rewards and flags (CACC: "collision", "done").
//  - frame() is what a replay draws of the current step (covey render): a JSON object in the format
//    the env family's drawing reads (covey/envs/<family>/draw.js; docs/architecture.md). By default
//    save_state(); an env overrides it where drawing needs more than its state (MPE: entity sizes
//    and colours). Called between steps only, never while stepping, so it may allocate.
// tests/env/contract_test.cpp checks this contract for every registered env.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/env/spec.h"

namespace covey {

struct GroupOutputs {
  float* obs = nullptr;           // [agents, obs_size]
  double* reward = nullptr;       // [agents]
  uint8_t* terminated = nullptr;  // [agents]
  uint8_t* truncated = nullptr;   // [agents]
  uint8_t* active = nullptr;      // [agents]
  uint8_t* action_mask = nullptr; // [agents, n] when the group has_action_mask, else null
  // Only for a group with an entity set, and only when its consumer asked for them; else null.
  float* entities = nullptr;       // [agents, E, F]
  uint8_t* entity_mask = nullptr;  // [agents, E] 0/1
  int32_t* entity_kind = nullptr;  // [agents, E] index into the spec's kinds (0 where masked)
};

struct OutputSlot {
  std::vector<GroupOutputs> groups;  // one per spec group, same order
  float* state = nullptr;            // [state_size]
  double* metrics = nullptr;         // [num_metrics]
  float* positions = nullptr;        // [num_agents, position_dim] when position_dim > 0
  uint8_t* episode_end = nullptr;    // [1]
};

// One group's actions for one env: exactly one pointer is set, by the group's space.
struct GroupActions {
  const int32_t* discrete = nullptr;  // [agents]
  const float* box = nullptr;         // [agents, action_size]
};
using ActionSlot = std::vector<GroupActions>;  // one per spec group

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  virtual void reset(uint64_t seed, const OutputSlot& out) = 0;
  virtual void step(const ActionSlot& actions, const OutputSlot& out) = 0;
  virtual void observe(const OutputSlot& out) const = 0;
  virtual nlohmann::json save_state() const = 0;
  virtual void load_state(const nlohmann::json& state) = 0;
  // Writes group `group`'s observations, [agents, obs_size], as float64 and returns true; or
  // returns false when the env's observations are float32 by definition.
  virtual bool observe_f64(size_t /*group*/, double* /*out*/) const { return false; }
  // Facts of the current step a replay prints beside rewards and flags; an empty object if none.
  virtual nlohmann::json step_facts() const;
  // What a replay draws of the current step; save_state() unless the env says otherwise.
  virtual nlohmann::json frame() const;
};

// Buffers for ONE env, laid out as a spec asks, with an OutputSlot pointing into them. For tools
// and tests; VectorEnv owns batched buffers instead. Entity buffers exist for the groups with an
// entity set unless `entities` is false (then their slot pointers are null).
struct EnvOutputs {
  explicit EnvOutputs(const EnvSpec& spec, bool entities = true);
  EnvOutputs(const EnvOutputs&) = delete;
  EnvOutputs& operator=(const EnvOutputs&) = delete;

  struct Group {
    std::vector<float> obs;
    std::vector<double> reward;
    std::vector<uint8_t> terminated, truncated, active, action_mask;
    std::vector<float> entities;
    std::vector<uint8_t> entity_mask;
    std::vector<int32_t> entity_kind;
  };
  std::vector<Group> groups;
  std::vector<float> state;
  std::vector<double> metrics;
  std::vector<float> positions;
  uint8_t episode_end = 0;
  OutputSlot slot;
};

// Action buffers for ONE env, laid out as a spec asks: [agents] int32 for a Discrete group,
// [agents, action_size] float32 for a Box group (the other vector of the pair stays empty), with an
// ActionSlot pointing into them. Move-only: a move keeps the buffers, so the slot stays valid.
struct EnvActions {
  explicit EnvActions(const EnvSpec& spec);
  EnvActions(EnvActions&&) = default;
  EnvActions& operator=(EnvActions&&) = default;
  EnvActions(const EnvActions&) = delete;
  EnvActions& operator=(const EnvActions&) = delete;

  std::vector<std::vector<int32_t>> discrete;  // [groups][agents]
  std::vector<std::vector<float>> box;         // [groups][agents * action_size]
  ActionSlot slot;
};

}  // namespace covey
