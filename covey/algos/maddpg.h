// The MADDPG family of actor-critics on replay (maddpg.cpp): MADDPG, DDPG, MATD3 and MASAC, one
// anatomy.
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
// policy smoothing and delayed actor updates (Fujimoto et al. 2018); MASAC, MADDPG's critics
// with SAC's stochastic actors, twin soft critics and a learned temperature (Haarnoja et al. 2018).
// MAD4PG (Barth-Maron et al. 2018's D4PG with MADDPG's critics, as Mava builds it): a
// categorical distributional critic on fixed atoms, trained on projected n-step targets.
enum class MaddpgVariant { kMaddpg, kDdpg, kMatd3, kMasac, kMad4pg };

// [algo_params] of the three; maddpg_table() gives every field's default and source.
struct MaddpgParams {
  // Zero until resolved: a foreign group's Networks (a value-based group's slot) keeps these.
  double actor_lr = 0, critic_lr = 0, gamma = 0, max_grad_norm = 0;
  int64_t buffer_size = 0, batch_size = 0, learning_starts = 0, n_step = 0;
  double updates_per_step = 0, target_update = 0;
  // Rows only some variants have keep these values in the others.
  double exploration_std = 0, logit_reg = 0;  // all but MASAC, whose stochastic actors explore
  std::string critic_input = "state";  // all but DDPG: "state" | "observations"
  int64_t policy_delay = 1;            // MATD3
  double target_noise = 0, target_noise_clip = 0;  // MATD3
  int64_t atoms = 51;                               // MAD4PG
  double v_min = -150, v_max = 150;                 // MAD4PG
  bool time_limit_bootstrap = false, checkpoint_replay = false;
};
const ParamTable<MaddpgParams>& maddpg_table(MaddpgVariant variant);
// "maddpg" | "ddpg" | "matd3" | "masac" | "mad4pg"
MaddpgVariant parse_maddpg_variant(const std::string& name);

// Mixed teams: each learning group learns with its own variant and [algo_params]
// (LearnerSetup::group_algos and group_params: MADDPG pursuers beside a DDPG prey). The keys of the
// one replay the family's groups share (maddpg_team_keys()) are the run's, and a group that sets
// them otherwise is an InputError.
const std::vector<std::string>& maddpg_team_keys();
// "maddpg" | "ddpg" | "matd3" | "masac" | "mad4pg"
bool is_maddpg_family(const std::string& name);

// [model] is the agent network's (value_based.h, agent_network_table()): the actor, and each
// critic with the same hidden layers. setup.learning_groups are every learning group of the team;
// those whose group_algos name no variant of the family (a value-based group) are `others`'s
// models, in order, which the critics read but this learner does not train.
std::unique_ptr<OffPolicyLearner> make_maddpg_family(const LearnerSetup& setup, MaddpgVariant variant,
                                                     OffPolicyLearner* others = nullptr);

}  // namespace covey::algos
