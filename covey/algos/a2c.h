// A2C learners (a2c.cpp): IA2C (local critics) and MAA2C (centralised critic), as in EPyMARL.
#pragma once

#include <memory>
#include <vector>

#include "covey/algos/on_policy.h"

namespace covey::algos {

std::vector<ParamDef> a2c_params(double entropy_coef, double target_update);
std::unique_ptr<OnPolicyLearner> make_a2c(const LearnerSetup& setup, bool centralised_critic);

}  // namespace covey::algos
