// VectorEnv: B copies of one env stepped together on a thread pool, into batch buffers a learner
// can wrap as tensors without copying.
//
// Buffers (row-major, contiguous, env index first; allocated once in the constructor):
//   per group g (group(g)), with A = agents in g:
//     obs [B, A, obs_size] float32        reward [B, A] float64
//     terminated, truncated, active [B, A] uint8 (0/1)
//     action_mask [B, A, n] uint8 when the group has_action_mask (else empty)
//     final_obs [B, A, obs_size], final_active [B, A]: see auto-reset below
//     acting [B, A] uint8: 1 where the agent acts at the next step (see agents that end below)
//     actions the caller writes before step(): discrete_actions(g) [B, A] int32 for a Discrete
//     group, box_actions(g) [B, A, action_size] float32 for a Box group
//     with entities requested (the constructor's `entities`) and a group with an entity set
//     (AgentGroup::entities, E entities of F features): entities, final_entities [B, A, E, F]
//     float32, entity_mask, final_entity_mask [B, A, E] uint8, entity_kind, final_entity_kind
//     [B, A, E] int32; otherwise these are empty and the envs are handed null entity pointers,
//     so a batch nobody reads entities from steps as fast as one without them
//   state, final_state [B, state_size] float32; metrics, final_metrics [B, num_metrics] float64;
//   positions [B, num_agents, position_dim] float32 (global agent order; empty when the spec has
//   none); episode_ended [B] uint8.
//
// step(): every action of the batch is validated first (covey/env/actions.h): an out-of-range or
// illegal discrete action, or a non-finite Box value, throws InputError naming the env, the agent
// and the value, and no env is stepped, so every buffer and env state stays as it was. Box values
// outside their bounds are clipped in place, or rejected when the factory has strict_actions.
// Then each env steps on the pool. step() allocates nothing.
//
// Same-step auto-reset: when env k's episode ends at a step, reward, terminated and truncated of
// k keep that step's values, its final observations, final global state, final active mask,
// final entities and final episode metrics are copied into final_obs, final_state, final_active,
// final_entities (with final_entity_mask and final_entity_kind) and final_metrics,
// episode_ended[k] = 1, and k is reset at once, so obs, state, active, action_mask, positions
// entities and metrics hold the next episode's start. Where episode_ended[k] == 0 the final_* rows of k
// are stale and must not be read.
//
// Agents that end while their episode goes on (a vehicle that arrives, crashes or reaches its own
// time limit): the env shows such an agent once more, at the step its flight ends, active with
// its final observation and its terminated or truncated flag; from the next step on it does not
// act, and the env may show a new agent in its slot from the next step's outputs on. acting says
// which agents act at the next step: after reset() and after an auto-reset, acting = active (the
// new episode's agents); otherwise acting = active and neither terminated nor truncated. So a new
// agent in a freed slot acts from the step after it appears, and nothing of the slot's previous
// agent (its value bootstrap, its recurrent state) reaches it: learners read acting, not active,
// for who acted at a step.
//
// Bootstrapping the value target of an agent that acted at a step:
//   terminated[k, i]          -> the task ended for it: no bootstrap (target = reward).
//   else episode_ended[k]     -> the episode's time limit: bootstrap from final_obs / final_state,
//                                since obs already holds the next episode's start.
//   else truncated[k, i]      -> its own time limit: bootstrap from obs / state (its final ones),
//                                and it does not continue.
//   else                      -> it goes on: bootstrap from obs / state.
// Seeding: env k's episode e (e = 0 at reset(), then 1, 2, ... at each auto-reset) starts from
// derive_seed(seed, k, e) (covey/core/random.h) under SeedScheme::kPerEnv (training). Under
// SeedScheme::kPerEpisode (evaluation) it is numbered j = e * B + k and starts from
// derive_seed(seed, j), so episode j has the same start whatever B is. Nothing depends on the thread count: each env
// is stepped by exactly one thread and writes only its own rows, so every buffer is bit-identical
// for any num_threads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/thread_pool.h"
#include "covey/env/env.h"
#include "covey/env/registry.h"

namespace covey {

class VectorEnv {
 public:
  struct Group {
    std::vector<float> obs, final_obs;
    std::vector<double> reward;
    std::vector<uint8_t> terminated, truncated, active, final_active, acting, action_mask;
    std::vector<int32_t> discrete_actions;
    std::vector<float> box_actions;
    std::vector<float> entities, final_entities;
    std::vector<uint8_t> entity_mask, final_entity_mask;
    std::vector<int32_t> entity_kind, final_entity_kind;
  };

  enum class SeedScheme { kPerEnv, kPerEpisode };

  // Makes num_envs >= 1 envs from the factory and resets them (episode 0 of each); num_threads
  // >= 1 counts the calling thread.
  // Under kPerEpisode, `listed_seeds` (optional) gives episodes 0, 1, ... their reset seeds
  // directly (a reference's evaluation seeds); episodes past the list derive theirs as usual.
  // `entities`: allocate and fill the entity buffers of the groups that have an entity set.
  VectorEnv(const EnvFactory& factory, int64_t num_envs, uint64_t seed, int num_threads = 1,
            SeedScheme scheme = SeedScheme::kPerEnv, std::vector<uint64_t> listed_seeds = {},
            bool entities = false);

  const EnvSpec& spec() const { return spec_; }
  int64_t num_envs() const { return num_envs_; }
  int num_threads() const { return pool_.num_threads(); }
  uint64_t seed() const { return seed_; }
  // Whether group g's entity buffers are filled (requested, and the group has an entity set).
  bool has_entities(int g) const { return !groups_[g].entity_mask.empty(); }

  // Restarts every env at episode 0 under a new root seed (or the current one); rewards, flags,
  // final_* and episode_ended are zeroed, so the buffers equal a newly constructed VectorEnv's.
  void reset(uint64_t seed);
  void reset() { reset(seed_); }
  // Validates the action buffers, then steps every env (see the header comment).
  void step();

  const Group& group(int g) const { return groups_[g]; }
  int32_t* discrete_actions(int g) { return groups_[g].discrete_actions.data(); }
  float* box_actions(int g) { return groups_[g].box_actions.data(); }
  // Group g's observation buffer, writable: for a layer between the envs and their actors that
  // changes what the actors see (covey robustness's perturbed observations). The envs' own state
  // is untouched, and the next step() overwrites the buffer.
  float* observations(int g) { return groups_[g].obs.data(); }
  const std::vector<float>& state() const { return state_; }
  const std::vector<float>& final_state() const { return final_state_; }
  const std::vector<double>& metrics() const { return metrics_; }
  const std::vector<double>& final_metrics() const { return final_metrics_; }
  const std::vector<float>& positions() const { return positions_; }
  const std::vector<uint8_t>& episode_ended() const { return episode_ended_; }
  // Whether the last step truncated some agent while its episode went on (its own time limit):
  // learners then need the final observations the step shows (see agents that end).
  bool any_own_truncation() const { return any_own_truncation_; }
  // Episodes env k has started since the last reset() (1 after reset()).
  int64_t episodes_started(int64_t k) const { return episode_[k] + 1; }
  // Under kPerEpisode: the number j of the episode env k is running now.
  int64_t episode_number(int64_t k) const { return episode_[k] * num_envs_ + k; }

  // Everything needed to continue exactly: the root seed, each env's episode counter, its
  // saved state and who acts next (acting; a state without it, from before it was saved, takes
  // acting = active). load_state() validates it against this VectorEnv (same env, same count; each
  // env's own load_state validates its state), restores every env and re-observes it, so the
  // buffers hold what they held at save time (rewards, flags and final_* zeroed). On an
  // InputError nothing has changed.
  nlohmann::json save_state() const;
  void load_state(const nlohmann::json& state);

  // Env k itself, for inspection (save_state); stepping it directly desynchronises the buffers.
  Env& env(int64_t k) { return *envs_[k]; }
  const Env& env(int64_t k) const { return *envs_[k]; }

 private:
  void validate();
  void step_env(int64_t k);
  void save_final(int64_t k);
  void update_acting(int64_t k);
  uint64_t episode_seed(int64_t k, int64_t episode) const;
  void clear_step_outputs();

  EnvSpec spec_;
  bool strict_actions_;
  SeedScheme scheme_;
  std::vector<uint64_t> listed_seeds_;
  int64_t num_envs_;
  uint64_t seed_;
  ThreadPool pool_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Group> groups_;
  std::vector<float> state_, final_state_, positions_;
  std::vector<uint8_t> own_truncation_;  // [B]: env k's last step truncated an agent mid-episode
  bool any_own_truncation_ = false;
  std::vector<double> metrics_, final_metrics_;
  std::vector<uint8_t> episode_ended_;
  std::vector<int64_t> episode_;
  std::vector<OutputSlot> slots_;
  std::vector<ActionSlot> action_slots_;
};

}  // namespace covey
