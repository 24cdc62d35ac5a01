// Actor: how one spec group acts on a VectorEnv, whatever makes its decisions (a learned model,
// a networked team with states and channels of its own, or a scripted policy). Evaluation
// (covey/eval) and the training loop's evaluations see policies only through this interface.
//
// The contract, over one batch of envs: start() once, before the first step (fresh per-env state;
// env k's episode number is env.episode_number(k), so per-episode randomness can be seeded from it
// and an episode does not depend on how many envs run); then, every step, act() writes the
// group's actions for the coming step (the greedy action, or with `stochastic` a draw in which env
// k uses only rngs[k]); after env.step(), stepped() advances the state, restarting it where an
// episode ended. An actor may report figures per episode (episode_metric_specs(), and env k's
// values for the episode that has just ended, asked after env.step() and before stepped()).
//
// TeamPolicy is an Actor that also has a deployment form, TeamActor, acting on raw observations
// of M envs with no VectorEnv (what a deployed stateful team, such as a networked one, needs).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <torch/torch.h>

#include "covey/core/random.h"
#include "covey/env/scripted_policy.h"
#include "covey/env/vector_env.h"
#include "covey/nn/actor_critic.h"

namespace covey::policy {

class Actor {
 public:
  virtual ~Actor() = default;
  virtual void start(const VectorEnv& /*env*/, uint64_t /*seed*/) {}
  virtual void act(VectorEnv& env, int group, bool stochastic, std::vector<FastRandom>& rngs) = 0;
  virtual void stepped(const VectorEnv& /*env*/) {}
  virtual std::vector<MetricDef> episode_metric_specs() const { return {}; }
  virtual void episode_metrics(int64_t /*env*/, double* /*out*/) const {}
};

// A loaded stateful team acting on raw observations, M envs stepped together. Each step:
// act(obs) with obs [M, agents, obs_size] (float) returns the greedy actions int64 [M, agents]
// (CPU), or with `sample` draws from the policy (torch's default generator; the team's state
// advances as after its greedy step, as in a stochastic evaluation); then stepped(ended), ended
// [M] (nonzero where that step ended env k's episode), before the next act(). Wrong shapes or
// calls out of order are InputErrors.
class TeamActor {
 public:
  virtual ~TeamActor() = default;
  virtual int64_t envs() const = 0;
  virtual int64_t agents() const = 0;
  virtual int64_t obs_size() const = 0;
  virtual torch::Tensor act(const torch::Tensor& obs, bool sample = false) = 0;
  virtual void stepped(const torch::Tensor& ended) = 0;
};

class TeamPolicy : public Actor {
 public:
  // Env k's e-th episode (e = 0, 1, ...) behaves as episode e * envs + k of an evaluation over
  // `envs` envs with `seed`, so a team actor fed an evaluation's observations takes its actions.
  virtual std::unique_ptr<TeamActor> team_actor(int64_t envs, uint64_t seed) const = 0;
};

// A learned model acting with one forward over every env and agent (under InferenceMode): the mode
// of its distribution, or a draw (categorical from env k's rngs[k], or Gaussian by Box-Muller from
// two of its uniforms per value). A recurrent model's hidden state starts at zero and is zeroed
// where an episode ends.
std::shared_ptr<Actor> model_actor(nn::GroupActorCritic model, torch::Device device);
// A scripted policy as an Actor (stochastic or not, it acts the same).
std::shared_ptr<Actor> scripted_actor(std::shared_ptr<const ScriptedPolicy> policy);

// Writes group g's actions drawn from probs [B, A, n] (any device), env k drawing from rngs[k]
// (never an action of probability 0).
void write_sampled_actions(VectorEnv& env, int g, const torch::Tensor& probs, std::vector<FastRandom>& rngs);

}  // namespace covey::policy
