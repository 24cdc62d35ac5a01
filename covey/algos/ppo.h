// PPO learners (ppo.cpp): IPPO (local critics) and MAPPO (centralised critic).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "covey/algos/on_policy.h"

namespace covey::algos {

// [algo_params] of IPPO and MAPPO; ppo_table() (ppo.cpp) gives every field's default and source.
struct PpoParams {
  double lr, critic_lr, adam_eps, gamma, gae_lambda;
  int64_t rollout_steps, epochs, minibatches;
  double clip, entropy_coef, value_coef, max_grad_norm, kl_coef, kl_target;
  bool clip_value;
  double huber_delta;
  bool value_norm, normalize_advantages;
  std::string reward_norm;
  int64_t chunk_length;
  bool kernel_steps;
};
const ParamTable<PpoParams>& ppo_table();

// The two losses of one minibatch (tensors of one shape; active is the 0/1 mask of agent-steps
// that count; values and old_values are critic outputs, targets the returns in the critic's space):
//   policy = -mean(min(rho A, clip(rho, 1-clip, 1+clip) A)),  rho = exp(log_probs - old_log_probs)
//   value  = mean(max(huber(targets - values), huber(targets - V_clipped))), V_clipped = old_values
//            + clip(values - old_values, -clip, clip) (without clip_value: the first term only)
// huber_delta <= 0 makes huber(e) = e^2 / 2.
torch::Tensor ppo_policy_loss(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                              const torch::Tensor& advantages, const torch::Tensor& active, double clip);
torch::Tensor ppo_value_loss(const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& targets,
                             const torch::Tensor& active, double clip, double huber_delta, bool clip_value);
// IPPO (local critics) or MAPPO (centralised_critic), its PpoParams and networks read from setup.
std::unique_ptr<OnPolicyLearner> make_ppo(const LearnerSetup& setup, bool centralised_critic);

}  // namespace covey::algos
