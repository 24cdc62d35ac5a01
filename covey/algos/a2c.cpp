// Advantage actor-critic for agent groups, as EPyMARL defines it (uoe-agents/epymarl,
// src/learners/actor_critic_learner.py; configs src/config/algs/ia2c.yaml and maa2c.yaml):
// IA2C's critic reads each agent's observation, MAA2C's ("central V") reads the global state.
//
// One update, top to bottom (one gradient step each for critic and actor per batch):
//  1. Rewards standardised by their running mean and std (standardise_rewards: True).
//  2. n-step targets from a target critic: G_t = sum_{k<n} gamma^k r_{t+k} + gamma^n V'(s_{t+n}),
//     the window stopping early at an episode's end (no bootstrap after a termination, the
//     final observation's value after a truncation) or at the end of the rollout.
//  3. Critic: mean squared error (G_t - V(s_t))^2 over active agent-steps; one Adam step.
//  4. Actor: advantages A_t = G_t - V(s_t) from the critic before its step (as the reference
//     does), loss -mean(A_t log pi(a_t|o_t) + entropy_coef * H(pi(.|o_t))); one Adam step.
//  5. Target critic: Polyak average with tau = target_update (IA2C: 0.01) when it is <= 1, else
//     a hard copy every target_update updates (MAA2C: 200).
// Both gradient steps clip the gradient norm at max_grad_norm (EPyMARL grad_norm_clip 10).
// With kernel_steps, a group that supports it computes steps 3 and 4's forward, losses and
// gradients with hand-written kernels instead of LibTorch's autograd (actor_critic_kernels.h).
#include <cmath>

#include "covey/algos/a2c.h"
#include "covey/algos/actor_critic_kernels.h"
#include "covey/rl/advantages.h"
#include "covey/rl/losses.h"

namespace covey::algos {

const ParamTable<A2cParams>& a2c_table(bool centralised_critic) {
  using P = A2cParams;
  auto make = [](double entropy_coef, double target_update) {
    return ParamTable<P>()
        .real("lr", &P::lr, 5e-4, 1e-7, 1.0, "actor and critic learning rate (EPyMARL lr 5e-4)")
        .real("critic_lr", &P::critic_lr, 5e-4, 1e-7, 1.0, "critic learning rate (EPyMARL uses lr for both)")
        .real("adam_eps", &P::adam_eps, 1e-8, 1e-12, 1.0, "Adam epsilon (EPyMARL: PyTorch's default 1e-8)")
        .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (EPyMARL default.yaml gamma 0.99)")
        .integer("n_steps", &P::n_steps, 5, 1, 10000, "n of the n-step targets (EPyMARL q_nstep 5)")
        .integer("rollout_steps", &P::rollout_steps, 25, 1, 100000,
                 "steps collected per env before each update (EPyMARL trains on whole episodes, "
                 "batch_size 10 from 10 parallel envs: 25 steps is one MPE episode)")
        .real("entropy_coef", &P::entropy_coef, entropy_coef, 0.0, 10.0,
              "entropy bonus weight (EPyMARL: ia2c 0.001, maa2c 0.01)")
        .real("target_update", &P::target_update, target_update, 0.0, 1e9,
              "target critic: Polyak tau when <= 1, else hard copy every N updates (EPyMARL "
              "target_update_interval_or_tau: ia2c 0.01, maa2c 200)")
        .real("max_grad_norm", &P::max_grad_norm, 10.0, 0.0, 1e9,
              "gradient norm clip, 0 = off (EPyMARL grad_norm_clip 10)")
        .choice("reward_norm", &P::reward_norm, "standardise", reward_norm_choices(),
                "reward normalisation: none, standardise (running mean and std), scale (running std of the "
                "discounted return) (EPyMARL standardise_rewards: True)")
        .boolean("kernel_steps", &P::kernel_steps, true,
                 "the critic's and actor's steps through hand-written kernels (sgemm MLPs, the losses' "
                 "gradients by hand) for groups that support them: feed-forward, shared parameters, "
                 "Discrete actions, on the CPU; false: LibTorch's autograd (covey's own; the same "
                 "losses to float rounding, docs/results/performance.md)");
  };
  static const ParamTable<P> ia2c = make(0.001, 0.01), maa2c = make(0.01, 200);
  return centralised_critic ? maa2c : ia2c;
}

namespace {

class A2c final : public StepwiseActorCritic {
 public:
  A2c(const LearnerSetup& setup, const A2cParams& p, const nn::ActorCriticOptions& model)
      : StepwiseActorCritic(setup, model, parse_reward_norm(p.reward_norm), p.gamma, p.rollout_steps), p_(p) {
    for (size_t i = 0; i < models_.size(); ++i) {
      auto& m = models_[i];
      actor_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          m->actor_parameters(), torch::optim::AdamOptions(p_.lr).eps(p_.adam_eps)));
      critic_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          m->critic_parameters(), torch::optim::AdamOptions(p_.critic_lr).eps(p_.adam_eps)));
      // The target is a whole copy of the group's networks, of which only the critic is used.
      targets_.push_back(extra_.register_module("target/" + group_name(i), nn::GroupActorCritic(m->options())));
      targets_.back()->to(setup.device);
      copy_into_target(i, 1.0);
      kernels_.push_back(p_.kernel_steps && ActorCriticKernels::supports(m) ? std::make_unique<ActorCriticKernels>(m)
                                                                             : nullptr);
    }
  }

 private:
  void copy_into_target(size_t i, double tau) {
    torch::NoGradGuard no_grad;
    auto source = models_[i]->critic_parameters();
    auto target = targets_[i]->critic_parameters();
    for (size_t k = 0; k < source.size(); ++k) target[k].mul_(1.0 - tau).add_(source[k] * tau);
  }

  StepStats update_group(size_t i, rl::GroupRollout& r) override {
    torch::Tensor targets;
    {
      torch::NoGradGuard no_grad;
      auto rewards = normalized_rewards(i, r);
      // A recurrent target critic reads the online critic's stored hidden states.
      auto next_values = rl::bootstrap_values(critic_values(targets_[i], r.critic_in, r.critic_h),
                                                 critic_values(targets_[i], r.final_critic_in, r.final_critic_h),
                                                 r.continues, r.truncated);
      targets = rl::n_step_returns(rewards, next_values, r.continues, p_.gamma, p_.n_steps);
    }

    const StepStats stats = kernels_[i] ? kernel_steps(i, r, targets) : autograd_steps(i, r, targets);
    double tau;
    if (target_due(p_.target_update, &tau)) copy_into_target(i, tau);
    return stats;
  }

  // Steps 3 and 4 through LibTorch's autograd.
  StepStats autograd_steps(size_t i, rl::GroupRollout& r, const torch::Tensor& targets) {
    auto& model = models_[i];
    const int64_t steps = r.steps();
    // Recurrent models unroll the whole rollout from its first stored hidden states.
    const bool recurrent = model->recurrent();
    const auto shape = r.actor_in.sizes();
    const std::vector<int64_t> tba = {shape[0], shape[1], shape[2]};
    auto seq = [&](const torch::Tensor& x) { return model->as_sequences(x, steps); };

    // The critic's loss.
    auto values = recurrent ? model->unroll_value(seq(r.critic_in.slice(0, 0, steps)), seq(r.critic_h.slice(0, 0, steps))[0],
                                                  seq(r.continues)).reshape(tba)
                            : critic_values(model, r.critic_in.slice(0, 0, steps));
    auto td = targets - values;
    auto value_loss = rl::masked_mean(td * td, r.active);
    // The critic's step and the actor's, with the advantages of the critic before its step: they
    // share no parameter, so they run side by side when the learner has two threads.
    auto advantages = td.detach();
    double critic_norm = 0, actor_norm = 0;
    torch::Tensor policy_loss, mean_entropy;
    auto critic_step = [&] {
      critic_norm = descend(*critic_optimizers_[i], value_loss, model->critic_parameters(), p_.max_grad_norm);
    };
    auto actor_step = [&] {
      torch::Tensor log_probs, entropy;
      if (recurrent) {
        auto dist = model->unroll_policy(seq(r.actor_in), r.action_mask.defined() ? seq(r.action_mask) : torch::Tensor(),
                                         seq(r.actor_h)[0], seq(r.continues));
        log_probs = dist.log_prob(seq(r.actions)).reshape(tba);
        entropy = dist.entropy().reshape(tba);
      } else {
        auto dist = rollout_policy(i, r);
        auto flat_actions = r.actions.reshape(r.actions.dim() == 3
                                                  ? std::vector<int64_t>{shape[0] * shape[1], shape[2]}
                                                  : std::vector<int64_t>{shape[0] * shape[1], shape[2], -1});
        log_probs = dist.log_prob(flat_actions).reshape(tba);
        entropy = dist.entropy().reshape(tba);
      }
      policy_loss = -rl::masked_mean(advantages * log_probs, r.active);
      mean_entropy = rl::masked_mean(entropy, r.active);
      actor_norm = descend(*actor_optimizers_[i], policy_loss - p_.entropy_coef * mean_entropy,
                           model->actor_parameters(), p_.max_grad_norm);
    };
    side_by_side(critic_step, actor_step);
    return {policy_loss.item<double>(), value_loss.item<double>(), mean_entropy.item<double>(), actor_norm, critic_norm};
  }

  // Steps 3 and 4 through the hand-written kernels: the critic's values, then its step beside
  // the actor's, as autograd_steps() makes them.
  StepStats kernel_steps(size_t i, rl::GroupRollout& r, const torch::Tensor& targets) {
    auto& k = *kernels_[i];
    auto& model = models_[i];
    const int64_t steps = r.steps();
    torch::Tensor advantages;
    {
      ProfileScope forward(profile_, "update: forward");
      advantages = targets.reshape({-1}) - k.critic_values(r.critic_in.slice(0, 0, steps));
    }
    double value_loss = 0, critic_norm = 0, actor_norm = 0;
    rl::SurrogateFigures f;
    auto critic_step = [&] {
      {
        ProfileScope forward(profile_, "update: forward");
        // A2C's loss is the squared error, twice huber_delta = 0's e^2 / 2.
        value_loss = 2.0 * k.value_loss({}, targets, r.active, rl::kNoValueClip, 0.0, 2.0);
      }
      {
        ProfileScope backward(profile_, "update: backward");
        k.critic_backward();
      }
      critic_norm = apply_gradients(*critic_optimizers_[i], model->critic_parameters(), p_.max_grad_norm, true);
    };
    auto actor_step = [&] {
      {
        ProfileScope forward(profile_, "update: forward");
        f = k.policy_gradient_forward(r.actor_in, r.action_mask, r.actions, advantages, r.active, p_.entropy_coef);
      }
      {
        ProfileScope backward(profile_, "update: backward");
        k.actor_backward();
      }
      actor_norm = apply_gradients(*actor_optimizers_[i], model->actor_parameters(), p_.max_grad_norm, true);
    };
    side_by_side(critic_step, actor_step);
    return {f.policy_loss, value_loss, f.entropy, actor_norm, critic_norm};
  }

  const A2cParams p_;
  std::vector<nn::GroupActorCritic> targets_;
  std::vector<std::unique_ptr<ActorCriticKernels>> kernels_;  // per group; null where LibTorch's autograd steps
};

}  // namespace

std::unique_ptr<OnPolicyLearner> make_a2c(const LearnerSetup& setup, bool centralised_critic) {
  // EPyMARL's actor-critic learners have no ValueNorm.
  return std::make_unique<A2c>(setup, a2c_table(centralised_critic).resolve(setup.params),
                               on_policy_model(setup.model, centralised_critic, /*value_norm=*/false));
}

}  // namespace covey::algos
