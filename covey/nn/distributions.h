// ActionDistribution: a policy's distribution over one group's actions, for a batch of rows.
//
// Categorical: logits [..., n]; illegal actions (mask 0) get logit -1e10, so they have
// probability 0, never get sampled and add nothing to the entropy. Actions are int64 [...].
// Gaussian: diagonal, mean [..., d] and a log-std broadcastable to it (state-independent in our
// policies). The sample is NOT clipped: the env clips it to its Box, and the unclipped value is
// what log_prob must see (clipping would make the log-probability of a boundary action wrong).
// log_prob and entropy sum over the action dimensions and return [...].
//
// parameters() packs a distribution into one tensor [..., k] (categorical: its log-probabilities;
// Gaussian: mean then log-std, k = 2d) and from_parameters() rebuilds it, so a learner can keep
// the acting policy of every row of a batch and compare later policies with it by kl().
#pragma once

#include <torch/torch.h>

namespace covey::nn {

class ActionDistribution {
 public:
  // mask: same shape as logits, nonzero = legal; an undefined tensor means every action is legal.
  static ActionDistribution categorical(const torch::Tensor& logits, const torch::Tensor& mask = {});
  static ActionDistribution gaussian(const torch::Tensor& mean, const torch::Tensor& log_std);
  static ActionDistribution from_parameters(const torch::Tensor& parameters, bool discrete);

  bool discrete() const { return discrete_; }
  torch::Tensor sample() const;  // uses torch's default generator
  torch::Tensor mode() const;    // argmax / mean: the greedy action
  torch::Tensor log_prob(const torch::Tensor& action) const;
  torch::Tensor entropy() const;
  torch::Tensor parameters() const;
  // KL(this || other), summed over the action dimensions, [...]: both of one kind and shape.
  // Illegal actions of a masked categorical (probability 0 here) add nothing.
  torch::Tensor kl(const ActionDistribution& other) const;
  // Categorical only: probabilities [..., n].
  torch::Tensor probs() const { return log_probs_.exp(); }
  const torch::Tensor& mean() const { return mean_; }
  torch::Tensor std() const { return log_std_.exp().expand_as(mean_); }

 private:
  bool discrete_ = true;
  torch::Tensor log_probs_;      // categorical: normalised log-probabilities
  torch::Tensor mean_, log_std_; // gaussian
};

}  // namespace covey::nn
