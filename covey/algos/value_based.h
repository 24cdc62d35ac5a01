// Value-based learners (value_based.cpp): IQL, VDN and QMIX, one anatomy with three mixers.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "covey/algos/off_policy.h"
#include "covey/core/param_table.h"
#include "covey/core/params.h"

namespace covey::algos {

// How the agents' Q-values combine: none (IQL: each agent learns its own Q from its own reward),
// the sum (VDN) or the QMIX mixer (covey/nn/mixers.h); the mixers learn the team's summed reward.
enum class Mixer { kNone, kVdn, kQmix };

// [algo_params] of IQL, VDN and QMIX; value_based_table() gives every field's default and source.
struct ValueBasedParams {
  double lr, gamma, max_grad_norm;
  int64_t buffer_size, batch_size, learning_starts, n_step;
  double updates_per_step, target_update;
  double epsilon_start, epsilon_finish;
  int64_t epsilon_anneal_steps;
  std::string epsilon_unit, epsilon_schedule;
  double bellman_rate;
  bool double_q, standardise_rewards, time_limit_bootstrap, checkpoint_replay;
  int64_t mixing_embed, hypernet_embed, hypernet_layers;  // QMIX only
};
const ParamTable<ValueBasedParams>& value_based_table(Mixer mixer);

// [model] of the off-policy family: the agent network (one per learning group), a GroupActorCritic
// without a critic: a value-based learner's logits are its Q-values, the MADDPG family's outputs
// are its actions (covey/algos/maddpg.h; its critics take the same hidden layers).
// Defaults from EPyMARL (src/config/default.yaml); marlbenchmark/off-policy's are the same.
struct AgentNetworkParams {
  int64_t hidden = 64;
  int64_t layers = 2;
  std::string activation = "relu";
  bool layer_norm = false;
  bool share_parameters = true;
  bool agent_id = true;
  bool recurrent = false;  // value-based learners only: trained on whole episodes
  std::string encoder = "none";
  int64_t encoder_embed = 64;
  std::string encoder_attention = "scalar";
  int64_t encoder_heads = 1;
};
const ParamTable<AgentNetworkParams>& agent_network_table();

// "iql" | "vdn" | "qmix"
Mixer parse_mixer(const std::string& name);

std::unique_ptr<OffPolicyLearner> make_value_based(const LearnerSetup& setup, Mixer mixer);

}  // namespace covey::algos
