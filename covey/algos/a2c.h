// A2C learners (a2c.cpp): IA2C (local critics) and MAA2C (centralised critic), as in EPyMARL.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "covey/algos/on_policy.h"

namespace covey::algos {

// [algo_params] of IA2C and MAA2C; a2c_table() (a2c.cpp) gives every field's default and source.
struct A2cParams {
  double lr, critic_lr, adam_eps, gamma;
  int64_t n_steps, rollout_steps;
  double entropy_coef, target_update, max_grad_norm;
  std::string reward_norm;
  bool kernel_steps;
};
// IA2C's table (centralised_critic false) and MAA2C's differ in two defaults, as EPyMARL's
// ia2c.yaml and maa2c.yaml do: entropy_coef and target_update.
const ParamTable<A2cParams>& a2c_table(bool centralised_critic);
// IA2C (local critics) or MAA2C (centralised_critic), its A2cParams and networks read from setup.
std::unique_ptr<OnPolicyLearner> make_a2c(const LearnerSetup& setup, bool centralised_critic);

}  // namespace covey::algos
