#include "covey/rl/counterfactual.h"

namespace covey::rl {

torch::Tensor others_joint_actions(const torch::Tensor& actions, int64_t n) {
  const int64_t agents = actions.size(-1);
  auto one_hot = torch::one_hot(actions, n).to(torch::kFloat32);  // [..., A, n]
  auto sizes = one_hot.sizes().vec();
  sizes.pop_back();
  sizes.back() = agents * n;
  auto joint = one_hot.reshape(sizes).unsqueeze(-2);  // [..., 1, A * n]
  // Row a keeps every block but its own.
  auto others = (1.0 - torch::eye(agents, one_hot.options())).repeat_interleave(n, /*dim=*/1);  // [A, A * n]
  return joint * others;
}

torch::Tensor counterfactual_advantages(const torch::Tensor& q, const torch::Tensor& probs,
                                        const torch::Tensor& actions) {
  auto taken = q.gather(-1, actions.unsqueeze(-1)).squeeze(-1);
  auto baseline = (probs * q).sum(-1);
  return taken - baseline;
}

}  // namespace covey::rl
