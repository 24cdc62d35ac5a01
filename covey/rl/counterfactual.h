// COMA's counterfactual credit assignment (Foerster et al. 2018, "Counterfactual Multi-Agent
// Policy Gradients"), as tensors over [..., A] agent rows of one group with n Discrete actions.
//
// A COMA critic reads, for agent a, what the others did and outputs one value per action a could
// have taken: Q(s, (u^-a, u'_a)) for every u'_a. Holding the others fixed, the baseline is the
// policy's expectation over a's own actions, and the advantage is how much better the action
// taken was than that expectation:
//   A^a = Q(s, u) - sum_{u'_a} pi^a(u'_a | o^a) Q(s, (u^-a, u'_a)).
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace covey::rl {

// actions int64 [..., A] -> [..., A, A * n]: row a holds every agent's one-hot action, agent a's
// own block zeroed (the critic must not see the action it scores).
torch::Tensor others_joint_actions(const torch::Tensor& actions, int64_t n);

// q [..., A, n], probs [..., A, n], actions int64 [..., A] -> [..., A], the advantage above.
torch::Tensor counterfactual_advantages(const torch::Tensor& q, const torch::Tensor& probs,
                                        const torch::Tensor& actions);

}  // namespace covey::rl
