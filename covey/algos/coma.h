// COMA (coma.cpp): counterfactual multi-agent policy gradients, Foerster et al. 2018, as PyMARL
// and EPyMARL implement it, for Discrete groups.
#pragma once

#include <memory>
#include <string>

#include "covey/algos/on_policy.h"

namespace covey::algos {

// [algo_params] of COMA; coma_table() (coma.cpp) gives every field's default and source.
struct ComaParams {
  double lr, critic_lr, adam_eps, gamma, td_lambda;
  int64_t rollout_steps;
  double entropy_coef, target_update, max_grad_norm;
  std::string reward_norm;
  bool standardise_returns;
};
const ParamTable<ComaParams>& coma_table();
// COMA with its ComaParams and networks read from setup. Its critic is centralised by definition
// (the registry's flag is unused); a Box group or a recurrent [model] is refused (InputError).
std::unique_ptr<OnPolicyLearner> make_coma(const LearnerSetup& setup, bool centralised_critic);

}  // namespace covey::algos
