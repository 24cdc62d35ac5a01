// The pieces every value-based learner shares (IQL, VDN, QMIX, and the critics of the
// actor-critics later), each a pure function of its tensors.
//
// Q-values are [..., n] over a Discrete group's actions; a mask (uint8, the same shape, 1 where an
// action is legal; undefined: all legal) restricts every max and argmax to legal actions.
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace covey::rl {

// argmax over the legal actions, int64 [...].
torch::Tensor masked_argmax(const torch::Tensor& q, const torch::Tensor& mask = {});

// The value a target bootstraps from at the next observation, [...]: with double_q (van Hasselt
// et al. 2016, EPyMARL's double_q) target_q at the online network's argmax, else max of target_q.
torch::Tensor next_state_values(const torch::Tensor& target_q, const torch::Tensor& online_q,
                                const torch::Tensor& mask, bool double_q);

// One-step or n-step TD targets: returns + discounts * next_values (TransitionReplay gives returns
// and discounts, discounts 0 where the episode terminated).
torch::Tensor td_targets(const torch::Tensor& returns, const torch::Tensor& discounts,
                         const torch::Tensor& next_values);

// Epsilon-greedy actions, int64 [...]: where a uniform draw is below epsilon, an action drawn
// uniformly among the legal ones, else the greedy one. Draws use torch's default generator.
torch::Tensor epsilon_greedy(const torch::Tensor& q, const torch::Tensor& mask, double epsilon);

// A linear schedule from `start` at t = 0 to `finish` at t = steps, constant after it (EPyMARL's
// DecayThenFlatSchedule, decay "linear"); steps <= 0 gives finish at once.
double linear_schedule(double start, double finish, int64_t steps, int64_t t);
// start * (finish / start)^(t / steps) until t = steps, then finish: the geometric decay that
// reaches finish at the same horizon (start and finish > 0; finish at once when start is 0).
double exponential_schedule(double start, double finish, int64_t steps, int64_t t);

// (1 - rate) * old + rate * target, elementwise: a target that moves only part of the way from a
// network's current value (rate 1: the target itself).
torch::Tensor partial_targets(const torch::Tensor& old, const torch::Tensor& target, double rate);

// Polyak averaging, target <- (1 - tau) target + tau online, parameter by parameter and buffer by
// buffer (tau = 1: a hard copy). The two modules must have the same structure.
void soft_update(torch::nn::Module& target, torch::nn::Module& online, double tau);

}  // namespace covey::rl
