// GroupActorCritic: the actor and the critic of one agent group, as on-policy algorithms use them.
//
// Inputs are per agent, [M, A, d] for M rows of the group's A agents (M = envs when acting,
// time x envs in an update):
//   actor_input(obs [M, A, obs])                   -> [M, A, obs (+ A when agent_id)]
//   critic_input(obs [M, A, obs], state [M, S])    -> local: the actor input; centralised: the
//                                                     state (+ agent one-hot), [M, A, S (+ A)]
// With input_norm, observations and states pass through running mean/std normalisers first
// (update_input_stats() feeds them; the trainer calls it once per collected step).
// policy() returns the action distribution over [M, A]; value() returns the critic's output in
// its own (ValueNorm-normalised when value_norm is on) space, [M, A]; values() maps that back to
// returns.
//
// share_parameters: one network for every agent of the group (MAPPO/IPPO default); otherwise A
// independent copies evaluated in one batched matmul (covey/nn/mlp.h).
//
// A network built with critic = false has the actor only: the agent network of a value-based
// learner (covey/algos/value_based.h), whose logits are its Q-values, so that greedy acting,
// deployment and checkpoints are the same as for an actor-critic's policy.
//
// bounded: a Box group's actor output (its Gaussian's mean) lies inside the Box, squashed by tanh.
//
// encoder: the actor, and a local critic, read the group's packed entity set (obs [M, A, E * (F +
// 2)], covey/env/entity_observations.h) through a set encoder each (covey/nn/set_encoder.h) whose
// output is their MLP's input (the paper's shared decoder). Not with agent_id or input_norm: an
// id or statistics over the packed rows would tie the network to one team size and layout.
//
// recurrent: actor and critic are MLP -> GRU -> linear head (MAPPO's recurrent policy); their
// hidden states, [M, A, hidden] each, are carried by the caller: policy() and value() take the
// state before the step and write the state after it to *h_out. A state starts at zero and is
// zeroed where an episode starts. unroll_policy()/unroll_value() run a stored sequence
// [L, S, A', d] from its first hidden state, zeroing the state after step k wherever
// continues[k] is 0, exactly as acting did.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/core/spaces.h"
#include "covey/nn/distributions.h"
#include "covey/nn/gru.h"
#include "covey/nn/mlp.h"
#include "covey/nn/model_options.h"
#include "covey/nn/normalizers.h"
#include "covey/nn/set_encoder.h"

namespace covey::nn {

class GroupActorCriticImpl : public torch::nn::Module {
 public:
  explicit GroupActorCriticImpl(const ActorCriticOptions& options);
  const ActorCriticOptions& options() const { return options_; }

  torch::Tensor actor_input(const torch::Tensor& obs) const;
  torch::Tensor critic_input(const torch::Tensor& obs, const torch::Tensor& state) const;
  void update_input_stats(const torch::Tensor& obs, const torch::Tensor& state);

  ActionDistribution policy(const torch::Tensor& actor_in, const torch::Tensor& action_mask = {},
                            const torch::Tensor& h = {}, torch::Tensor* h_out = nullptr);
  torch::Tensor value(const torch::Tensor& critic_in, const torch::Tensor& h = {}, torch::Tensor* h_out = nullptr);
  // The actor's raw output [M, A, out]: a Discrete group's logits (a value-based learner's
  // Q-values), a Box group's means.
  torch::Tensor actor_output(const torch::Tensor& actor_in, const torch::Tensor& h = {},
                             torch::Tensor* h_out = nullptr) {
    return actor_out(actor_in, h, h_out);
  }
  // A bounded Box actor's output before the tanh (what a squashed-Gaussian policy samples around;
  // covey/rl/soft_actor_critic.h), and its log-std [C, d]. Feed-forward networks only.
  torch::Tensor actor_unsquashed_output(const torch::Tensor& actor_in) {
    return run(actor_encoder_, actor_, actor_gru_, actor_head_, actor_in, {}, nullptr);
  }
  const torch::Tensor& log_std() const { return log_std_; }
  ActionDistribution unroll_policy(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                   const torch::Tensor& h0, const torch::Tensor& continues);
  // The actor's raw outputs over a stored sequence, [L, S, A', out] (a recurrent value-based
  // learner's Q-values over an episode).
  torch::Tensor unroll_actor_output(const torch::Tensor& actor_in, const torch::Tensor& h0,
                                    const torch::Tensor& continues);
  torch::Tensor unroll_value(const torch::Tensor& critic_in, const torch::Tensor& h0, const torch::Tensor& continues);
  bool recurrent() const { return options_.recurrent; }
  int64_t hidden_size() const { return options_.hidden; }
  // A [T, B, A, ...] rollout tensor as sequences of L steps: [L, S, A', ...], S = (T / L) * B * A
  // with shared parameters (A' = 1), else S = (T / L) * B (A' = A). T must be a multiple of L.
  torch::Tensor as_sequences(const torch::Tensor& x, int64_t length) const;
  torch::Tensor values(const torch::Tensor& value_out) const;  // ValueNorm-denormalised
  // The normaliser critics regress against; undefined-module when value_norm is off.
  ValueNorm& value_norm() { return value_norm_; }

  Mlp& actor() { return actor_; }
  Mlp& critic() { return critic_; }
  bool has_encoder() const { return options_.encoder.enabled(); }
  // Whether the actor reads teams and entity sets of any size: a set encoder other than concat,
  // one network for every agent, no agent id. Its observations are then [M, A', E' * (F + 2)]
  // for any A' and E' >= 1 (the packed sets of another team size); otherwise the trained sizes.
  bool reads_any_team_size() const;
  std::vector<torch::Tensor> actor_parameters();   // actor body and log-std
  std::vector<torch::Tensor> critic_parameters();

  // [M, A', d] <-> the copies layout of the networks, [C, N, d]. With shared parameters A' may be
  // anything (an update feeds single agent rows, [M, 1, d]); otherwise A' = A.
  torch::Tensor to_copies(const torch::Tensor& x) const;
  torch::Tensor from_copies(const torch::Tensor& y, int64_t rows, int64_t agents) const;
  // A [T, B, A, ...] rollout tensor as the rows an update samples: [T*B*A, 1, ...] with shared
  // parameters (every agent's step is a row), else [T*B, A, ...] (a row holds every agent).
  torch::Tensor as_rows(const torch::Tensor& x) const;

 private:
  torch::Tensor with_agent_id(const torch::Tensor& x) const;
  // (Encoder,) body, then (recurrent) activation, GRU and head, on the copies layout; returns the
  // output.
  torch::Tensor run(SetEncoder& encoder, Mlp& body, StackedGru& gru, StackedLinear& head, const torch::Tensor& x,
                    const torch::Tensor& h, torch::Tensor* h_out);
  torch::Tensor actor_out(const torch::Tensor& actor_in, const torch::Tensor& h, torch::Tensor* h_out);
  ActionDistribution distribution(const torch::Tensor& out, const torch::Tensor& action_mask) const;

  ActorCriticOptions options_;
  Mlp actor_{nullptr}, critic_{nullptr};
  SetEncoder actor_encoder_{nullptr}, critic_encoder_{nullptr};  // with options.encoder only
  StackedGru actor_gru_{nullptr}, critic_gru_{nullptr};
  StackedLinear actor_head_{nullptr}, critic_head_{nullptr};
  torch::Tensor log_std_;  // [C, d] for Box actions
  RunningMeanStd obs_stats_{nullptr}, state_stats_{nullptr};
  ValueNorm value_norm_{nullptr};
};
TORCH_MODULE(GroupActorCritic);

}  // namespace covey::nn
