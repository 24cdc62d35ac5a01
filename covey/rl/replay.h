// TransitionReplay: the replay storage of the off-policy learners, one buffer for the groups a
// learner reads (so a mixer or a centralised critic sees every group's agents at the same
// transitions), preallocated once, sampled uniformly.
//
// Layout. The buffer is a ring of `slots` vector steps of B envs (capacity in transitions,
// rounded up to whole vector steps: slots = ceil(capacity / B)). Per learning group, [slots, B, A, ...]:
//   obs, next_obs     the observation before the step, and after it (the final observation where
//                     the step ended the episode, so a truncated episode bootstraps from it)
//   actions           int64 [.., A] (Discrete) or float32 [.., A, d] (Box, as sent to the env)
//   next_mask         uint8 [.., A, n], the legal actions after the step (all legal where the
//                     episode ended: the env keeps no final mask); only for masked groups
//   active            1 where the agent acted at the step (VectorEnv's acting before it; 0: an
//                     inactive slot, or an agent whose flight ended before: masked out of losses)
//   rewards           float32, the env's rewards
//   continues         1 where the agent's next step belongs to the same episode
//   bootstrap         1 where the agent's target bootstraps from next_obs: it goes on, or it was
//                     truncated, by its episode's time limit or by its own while the episode goes
//                     on (VectorEnv: agents that end); a termination gives 0
// and per team, [slots, B, ...]: state and next_state (the final state where the episode ended),
// team_reward (the sum of every stored agent's reward: what a mixer's Q_tot learns, EPyMARL's
// scalarisation), team_bootstrap (0 only when the episode ended with no stored agent to
// bootstrap: a termination), ended (1 where the step ended the episode).
//
// Filling, every vector step: begin_step(env) before env.step() copies what the agents saw;
// end_step(env, actions) after it writes what happened and advances the ring (the oldest vector
// step is overwritten once it is full).
//
// Sampling, uniform over stored transitions (slot, env), with n-step returns: from transition t
// the window is m <= n steps of t's env, stopping after the step that ended the episode and at the
// newest stored step. Per agent, with alive_k = prod_{j<k} continues_{t+j}:
//   returns   = sum_{k<m} gamma^k alive_k r_{t+k}      weights = sum_{k<m} gamma^k alive_k
//   discounts = gamma^m alive_{m-1} bootstrap_{t+m-1}   next_obs = next_obs_{t+m-1}
// and for the team the same with team_reward and team_bootstrap (alive = 1 inside the window).
// An agent whose own flight ends inside a window of n > 1 steps while the episode goes on gets
// discounts = 0 there (alive_{m-1} = 0), as if terminated: a centralised learner bootstraps from
// every agent's next_obs at one step, so one agent's earlier final observation has no place in
// it. With n = 1 its truncation bootstraps exactly.
// A target is then returns + discounts * Q(next), and `weights` lets a learner standardise
// rewards inside the sum exactly: sum gamma^k (r_k - mu) / sigma = (returns - mu * weights) / sigma.
// Index draws use torch's default generator, so a run's seed (and its checkpointed generator
// state) fixes them.
//
// Whole episodes, for recurrent learners (EPyMARL's episode buffer, read from the same ring):
// sample_episodes() draws stored episode starts uniformly and returns L = length steps of each
// from its first, [L, N, ...]; valid[k] is 1 while step k belongs to the episode (the steps after
// its end, or past the newest stored step, hold other data and must be masked). A step starts an
// episode when the step before it in its env's column ended one; the first step the buffer
// stored counts as a start too (a run's envs begin fresh), the oldest step of a ring that has
// wrapped does not (what came before it is overwritten). After a resume without the replay
// (checkpoint_replay = false) the first stored steps are taken as a start although the envs are
// mid-episode: one more inexactness of that mode.
//
// Reward moments: the mean and standard deviation of every reward stored so far (per group over
// its active agents, and of the team reward), which value-based learners standardise with
// (EPyMARL's standardise_rewards keeps the same running moments, over the rewards it samples).
//
// save()/load() write every stored transition, the reward moments and the ring position into a torch archive;
// load() refuses (InputError) an archive whose shapes do not match this buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "covey/env/spec.h"
#include "covey/env/vector_env.h"

namespace covey::rl {

struct GroupTransitions {
  torch::Tensor obs, actions, active, next_obs, next_mask, returns, weights, discounts;  // [N, A, ...]
};

struct ReplayBatch {
  std::vector<GroupTransitions> groups;  // per learning group, in the buffer's order
  torch::Tensor state, next_state;       // [N, S]
  torch::Tensor team_returns, team_weights, team_discounts;  // [N]
};

struct GroupEpisodes {
  torch::Tensor obs, actions, active, rewards, next_obs, next_mask, bootstrap;  // [L, N, A, ...]
};

struct EpisodeBatch {
  std::vector<GroupEpisodes> groups;  // per learning group, in the buffer's order
  torch::Tensor state, next_state;    // [L, N, S]
  torch::Tensor team_reward, team_bootstrap, ended, valid;  // [L, N] (float32)
};

class TransitionReplay {
 public:
  // groups: the spec group indices the buffer stores (the learning groups, ascending).
  TransitionReplay(const EnvSpec& spec, std::vector<int> groups, int64_t num_envs, int64_t capacity,
                   torch::Device device);

  int64_t capacity() const { return slots_ * envs_; }  // transitions
  int64_t size() const { return filled_ * envs_; }     // transitions stored

  void begin_step(const VectorEnv& env);
  // actions: per stored group, what was written to the env (int64 [B, A] or float [B, A, d]).
  void end_step(const VectorEnv& env, const std::vector<torch::Tensor>& actions);

  // How a window that ends with a truncated episode is valued: bootstrapped from the final
  // observation (kBootstrap, the correct treatment of a time limit), or as if the episode had
  // terminated (kAsTermination: what EPyMARL's runner stores for a time limit, so that its
  // targets are finite-horizon returns).
  enum class Truncation { kBootstrap, kAsTermination };
  // A learner's time_limit_bootstrap hyperparameter as the Truncation it asks for.
  static Truncation truncation(bool time_limit_bootstrap) {
    return time_limit_bootstrap ? Truncation::kBootstrap : Truncation::kAsTermination;
  }
  // `batch` transitions drawn uniformly with replacement; InputError when the buffer is empty.
  ReplayBatch sample(int64_t batch, int64_t n_step, double gamma, Truncation truncation = Truncation::kBootstrap) const;
  // The transitions at (slots[i], envs[i]) (int64 [N] each), with n-step returns as above.
  ReplayBatch gather(const torch::Tensor& slots, const torch::Tensor& envs, int64_t n_step, double gamma,
                     Truncation truncation = Truncation::kBootstrap) const;

  // `episodes` whole episodes drawn uniformly with replacement among the stored starts, `length`
  // steps each (above); InputError when no start is stored.
  EpisodeBatch sample_episodes(int64_t episodes, int64_t length) const;

  struct Moments {
    double count = 0, mean = 0, m2 = 0;
    void add(const torch::Tensor& values);  // Chan et al.'s parallel update, in double
    double stddev() const;                     // sqrt(variance + 1e-8); 1 before any value
  };
  const Moments& reward_moments(size_t group) const { return reward_moments_[group]; }
  const Moments& team_reward_moments() const { return team_moments_; }

  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  struct Group {
    torch::Tensor obs, actions, active, next_obs, next_mask, rewards, continues, bootstrap;
  };
  // Every stored tensor with where it goes in the archive (masks only for masked groups).
  struct Stored {
    std::string part, name;
    torch::Tensor tensor;
  };
  std::vector<Stored> stored() const;
  std::vector<const Moments*> all_moments() const;  // per group, then the team's

  std::vector<int> group_ids_;
  std::vector<std::string> names_;  // the stored groups' names
  int64_t slots_, envs_;
  torch::Device device_;
  std::vector<Group> groups_;
  torch::Tensor state_, next_state_, team_reward_, team_bootstrap_, ended_;
  int64_t head_ = 0;    // the slot the next step writes
  int64_t filled_ = 0;  // slots holding a transition
  std::vector<torch::Tensor> active_before_;
  std::vector<Moments> reward_moments_;
  Moments team_moments_;  // per group [B, A]: who acted, from begin_step to end_step
};

}  // namespace covey::rl
