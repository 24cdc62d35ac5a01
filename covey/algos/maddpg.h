// Deterministic-policy actor-critics on replay (maddpg.cpp): MADDPG, DDPG and MATD3, one anatomy.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "covey/algos/off_policy.h"
#include "covey/core/param_table.h"
#include "covey/core/params.h"

namespace covey::algos {

// MADDPG (Lowe et al. 2017): each agent's critic sees the team's context and every learning
// agent's action; DDPG (Lillicrap et al. 2016) the same learner with a critic on the agent's own
// observation and action; MATD3 (Ackermann et al. 2019) MADDPG with TD3's twin critics, target
// policy smoothing and delayed actor updates (Fujimoto et al. 2018).
enum class DeterministicVariant { kMaddpg, kDdpg, kMatd3 };

// [algo_params] of the three; deterministic_pg_table() gives every field's default and source.
struct DeterministicPgParams {
  double actor_lr, critic_lr, gamma, max_grad_norm;
  int64_t buffer_size, batch_size, learning_starts, n_step;
  double updates_per_step, target_update;
  double exploration_std, logit_reg;
  // Rows only some variants have keep these values in the others.
  std::string critic_input = "state";  // MADDPG and MATD3: "state" | "observations"
  int64_t policy_delay = 1;            // MATD3
  double target_noise = 0, target_noise_clip = 0;  // MATD3
  bool time_limit_bootstrap, checkpoint_replay;
};
const ParamTable<DeterministicPgParams>& deterministic_pg_table(DeterministicVariant variant);
DeterministicVariant parse_deterministic_variant(const std::string& name);  // "maddpg" | "ddpg" | "matd3"

// Mixed teams: each learning group learns with its own variant and [algo_params]
// (LearnerSetup::group_algos and group_params: MADDPG pursuers beside a DDPG prey). The keys of the
// one replay the team shares (team_keys()) are the run's, and a group that sets them otherwise is
// an InputError.
const std::vector<std::string>& deterministic_pg_team_keys();

// [model] is the agent network's (value_based.h, agent_network_table()): the actor, and each
// critic with the same hidden layers.
std::unique_ptr<OffPolicyLearner> make_deterministic_pg(const LearnerSetup& setup, DeterministicVariant variant);

}  // namespace covey::algos
