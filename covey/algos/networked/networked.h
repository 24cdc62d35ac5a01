// The networked actor-critics of deeprl_network (Chu et al., ICLR 2020): net_ia2c, net_ia2c_fp,
// consensusnet, neurcomm, commnet, dial, as registry entries (covey/algos/registry.h).
//
// Each agent has its own LSTM actor-critic (covey/policy/networked_model.h), all agents' copies
// stacked so that a step of the whole team is a few batched matmuls. The graph is the env's
// communication topology (comm_topology chain, all or adjacency; with none, the chain of
// comm_hops; range, which changes every step, is refused); what
// agents exchange besides their observations (the env's channel shares those) crosses a
// TensorChannel with the env's comm_* configuration: fingerprints and learned messages as the
// actors read them, neighbours' current actions as the critics read them (clean with
// critic_channel = "clean") and, for ConsensusNet, the LSTM weights (clean with
// consensus_channel = "clean").
//
// The family is two parts: the team (team.h: acting, channels, the evaluation and deployment
// forms, checkpoints and the policy loader) and its learner (learner.cpp: collection and the
// update, its steps listed in the order the code runs them, on the shared estimators of
// covey/rl). The graph may be any fixed topology: the spatial discount counts hops on it.
// It supports envs with one learning group of Discrete agents (as CACC's); any other spec is an
// InputError at setup naming the env and what it has.
//
// Departure options, each off by default (docs/networked.md says when they help): epochs
// repeats 3-4 (clip > 0: PPO's clipped ratio to the acting policy); value_norm makes the critics
// regress ValueNorm-standardised returns; [model] share_parameters gives every agent the agents'
// mean gradient from equal initial weights (same_initial_weights: equal start only);
// consensus_scope = "all" averages every weight after each update, consensus_rounds times.
// Evaluations over a private channel report team_epsilon_episode: the epsilon the most-heard
// agent spent in the episode on the messages and fingerprints it sent (basic composition).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "covey/algos/registry.h"
#include "covey/comm/topology.h"
#include "covey/core/param_table.h"
#include "covey/policy/networked_model.h"

namespace covey::algos {

// [algo_params] of the networked family; networked_table() gives every field's default and
// source. The last four are rows of one variant's table only (dial; consensusnet); the others'
// fields keep the defaults given here, which the reference's networks have.
struct NetworkedParams {
  double lr, rmsp_alpha, rmsp_epsilon, max_grad_norm, gamma, entropy_coef, value_coef;
  int64_t rollout_steps;
  double gae_lambda;
  std::string terminal_value;
  int64_t epochs;
  double clip;
  bool same_initial_weights, value_norm, normalize_advantages;
  double reward_divisor, spatial_discount;
  std::string critic_channel;
  bool own_action_input = true;
  std::string consensus_channel = "comm", consensus_scope = "lstm";
  int64_t consensus_rounds = 1;
};
const ParamTable<NetworkedParams>& networked_table(policy::NetVariant variant);

// [model] of the networked family: every agent's network sizes and whether they share weights.
struct NetworkedModelParams {
  int64_t fc, hidden;
  bool share_parameters;
};
const ParamTable<NetworkedModelParams>& networked_model_table();

std::vector<AlgorithmEntry> networked_algorithms();

// The spatial discount matrix W [A, A] with W[j, i] = alpha^d(i, j), d the hop distance on the
// graph (comm::hop_distances; on a chain |i - j|), 0 between agents no path joins (alpha 1: the
// global reward for everyone, joined or not); r~ = r W.
torch::Tensor spatial_discount_matrix(const comm::Topology& graph, double alpha);

// The consensus step on stacked weights [A, ...]: w_i <- (w_i + sum_k received[i, k]) /
// (1 + neighbours of i), received [A, K, ...] with slot_mask [A, K] (1 where slot k has a sender).
torch::Tensor consensus_average(const torch::Tensor& weights, const torch::Tensor& received,
                                const torch::Tensor& slot_mask);

}  // namespace covey::algos
