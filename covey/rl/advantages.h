// Advantage and return estimators over a rollout of T steps. Every tensor is [T, ...] with the
// same trailing shape (envs, agents).
//
// The episode structure of a rollout is given per step t:
//   next_values[t]  the value to bootstrap from after step t: V(s_{t+1}) when the episode goes on,
//                   V(final observation) when step t hit the time limit (truncation), 0 when the
//                   task ended (termination);
//   continues[t]    1 when step t+1 belongs to the same episode (for this agent), else 0.
// Keeping termination (no bootstrap) and truncation (bootstrap from the final observation) apart
// is what these two tensors encode; the estimators never look past an episode's end.
#pragma once

#include <torch/torch.h>

namespace covey::rl {

// next_values[t] = continues[t] * values_all[t + 1] + truncated[t] * final_values[t], where
// values_all is [T + 1, ...] (index T: the state after the last step).
torch::Tensor bootstrap_values(const torch::Tensor& values_all, const torch::Tensor& final_values,
                               const torch::Tensor& continues, const torch::Tensor& truncated);

// GAE(lambda) (Schulman et al. 2016): delta_t = r_t + gamma * next_values[t] - values[t];
// A_t = delta_t + gamma * lambda * continues[t] * A_{t+1}. Returns the advantages; the value
// targets are advantages + values.
torch::Tensor gae_advantages(const torch::Tensor& rewards, const torch::Tensor& values,
                             const torch::Tensor& next_values, const torch::Tensor& continues,
                             double gamma, double lambda);

// n-step returns (EPyMARL's nstep_returns): G_t = sum_{k<m} gamma^k r_{t+k} + gamma^m
// next_values[t+m-1], where m <= n stops early at an episode's end or at the rollout's end.
torch::Tensor n_step_returns(const torch::Tensor& rewards, const torch::Tensor& next_values,
                             const torch::Tensor& continues, double gamma, int64_t n);

}  // namespace covey::rl
