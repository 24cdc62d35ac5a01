// COMA for Discrete agent groups: Foerster et al. 2018, "Counterfactual Multi-Agent Policy
// Gradients", as EPyMARL implements it (uoe-agents/epymarl, src/learners/coma_learner.py,
// src/modules/critics/coma.py, src/config/algs/coma.yaml), with PyMARL's TD(lambda) critic
// targets (oxwhirl/pymarl, src/config/algs/coma.yaml: td_lambda 0.8) where EPyMARL uses n-step
// returns (q_nstep 5).
//
// The critic of agent a reads the global state, the agent's one-hot id and every other agent's
// one-hot action, and outputs one value per action a could have taken: Q(s, (u^-a, u'_a)). The
// actor is the group's policy network; acting is sampling from it (EPyMARL's soft_policies).
//
// One update, top to bottom (one gradient step each for critic and actor per batch):
//  1. Rewards standardised by their running mean and std (reward_norm).
//  2. The team's next actions: the rollout's own where the episode goes on, sampled from the
//     current policy after the rollout's last step and at a truncated episode's final observation
//     (EPyMARL samples actions at an episode's last state too; with no action mask given for those
//     observations, the sample is unmasked); the target critic's value of the
//     action taken, Q'(s_t, u_t), for t = 0..T and at those final observations.
//  3. TD(lambda) targets G_t = r_t + gamma ((1 - lambda) Q'(s_{t+1}, u_{t+1}) + lambda G_{t+1}),
//     no bootstrap after a termination, Q' of the final observation after a truncation, Q' after
//     the rollout's last step. With standardise_returns the critic works in standardised return
//     space: Q' is mapped back to returns with the running statistics, the targets update them,
//     and are standardised with them (EPyMARL's standardise_returns).
//  4. Critic: mean squared error (G_t - Q(s_t, u_t))^2 over active agent-steps; one Adam step.
//  5. Actor: counterfactual advantages from the critic's values before its step (as the
//     reference does), A^a = Q(s, u) - sum_{u'} pi^a(u' | o^a) Q(s, (u^-a, u')) (covey/rl/
//     counterfactual.h); loss -mean(A log pi(u_a | o^a) + entropy_coef H(pi(. | o^a))); one Adam
//     step.
//  6. Target critic: a hard copy every target_update updates (EPyMARL 200) when it is > 1, else a
//     Polyak average with tau = target_update.
// Both gradient steps clip the gradient norm at max_grad_norm (EPyMARL grad_norm_clip 10).
//
// Each agent's critic learns its own return (covey's per-agent rewards; EPyMARL's COMA requires a
// common reward, which covey's cooperative MPE tasks share but for the collision terms). The
// critic conditions on the actions of its own group's agents; other groups are part of the world
// it sees through the state.
#include "covey/algos/coma.h"

#include <cmath>

#include "covey/core/error.h"
#include "covey/nn/q_critic.h"
#include "covey/rl/advantages.h"
#include "covey/rl/counterfactual.h"
#include "covey/rl/losses.h"
#include "covey/rl/q_learning.h"

namespace covey::algos {

const ParamTable<ComaParams>& coma_table() {
  using P = ComaParams;
  static const auto table =
      ParamTable<P>()
          .real("lr", &P::lr, 5e-4, 1e-7, 1.0, "actor learning rate (EPyMARL coma.yaml lr 5e-4)")
          .real("critic_lr", &P::critic_lr, 5e-4, 1e-7, 1.0,
                "critic learning rate (EPyMARL uses lr for both; PyMARL critic_lr 5e-4)")
          .real("adam_eps", &P::adam_eps, 1e-8, 1e-12, 1.0, "Adam epsilon (EPyMARL: PyTorch's default 1e-8)")
          .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (EPyMARL default.yaml gamma 0.99)")
          .real("td_lambda", &P::td_lambda, 0.8, 0.0, 1.0,
                "lambda of the critic's TD(lambda) targets (PyMARL coma.yaml td_lambda 0.8; EPyMARL "
                "uses n-step returns, q_nstep 5)")
          .integer("rollout_steps", &P::rollout_steps, 25, 1, 100000,
                   "steps collected per env before each update (EPyMARL trains on whole episodes, "
                   "batch_size 10 from 10 parallel envs: 25 steps is one MPE episode)")
          .real("entropy_coef", &P::entropy_coef, 0.01, 0.0, 10.0, "entropy bonus weight (EPyMARL coma.yaml 0.01)")
          .real("target_update", &P::target_update, 200, 0.0, 1e9,
                "target critic: hard copy every N updates when > 1, else Polyak tau (EPyMARL "
                "target_update_interval_or_tau 200)")
          .real("max_grad_norm", &P::max_grad_norm, 10.0, 0.0, 1e9,
                "gradient norm clip, 0 = off (EPyMARL grad_norm_clip 10)")
          .choice("reward_norm", &P::reward_norm, "standardise", reward_norm_choices(),
                  "reward normalisation: none, standardise (running mean and std), scale (running std of the "
                  "discounted return) (EPyMARL's learners standardise_rewards)")
          .boolean("standardise_returns", &P::standardise_returns, true,
                   "the critic regresses standardised returns, by running statistics per agent (EPyMARL "
                   "coma.yaml standardise_returns True)");
  return table;
}

namespace {

class Coma final : public StepwiseActorCritic {
 public:
  Coma(const LearnerSetup& setup, const ComaParams& p, const nn::ActorCriticOptions& model)
      : StepwiseActorCritic(setup, model, parse_reward_norm(p.reward_norm), p.gamma, p.rollout_steps), p_(p) {
    for (size_t i = 0; i < models_.size(); ++i) {
      auto& m = models_[i];
      const auto& o = m->options();
      const std::string g = group_name(i);
      if (!o.action_space.is_discrete()) {
        throw InputError("algo = \"coma\": group '" + g +
                         "' has Box actions; COMA's critic scores each of an agent's Discrete actions "
                         "(maa2c, mappo and the MADDPG family take Box actions)");
      }
      // The critic reads what the group's centralised critic input holds (state, agent id) and
      // the others' one-hot actions.
      const auto probe = torch::zeros({1, o.num_agents, o.obs_size});
      nn::QCriticOptions c;
      c.num_agents = o.num_agents;
      c.in = m->critic_input(probe, torch::zeros({1, o.state_size})).size(-1) + o.num_agents * o.action_space.n();
      c.hidden = o.hidden;
      c.layers = o.layers;
      c.activation = o.activation;
      c.input_layer_norm = o.input_layer_norm;
      c.share_parameters = o.share_parameters;
      c.out = o.action_space.n();
      critics_.push_back(extra_.register_module("critic/" + g, nn::QCritic(c)));
      targets_.push_back(extra_.register_module("target_critic/" + g, nn::QCritic(c)));
      critics_.back()->to(setup.device);
      targets_.back()->to(setup.device);
      rl::soft_update(*targets_[i], *critics_[i], 1.0);
      actor_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          m->actor_parameters(), torch::optim::AdamOptions(p_.lr).eps(p_.adam_eps)));
      critic_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          critics_.back()->parameters(), torch::optim::AdamOptions(p_.critic_lr).eps(p_.adam_eps)));
      if (p_.standardise_returns) {
        return_stats_.push_back(extra_.register_module(
            "return_stats/" + g, nn::RunningMeanStd(std::vector<int64_t>{o.num_agents})));
        return_stats_.back()->to(setup.device);
      }
    }
  }

 private:
  int64_t num_actions(size_t i) const { return models_[i]->options().action_space.n(); }

  // Q(s, (u^-a, u'_a)) for every own action u'_a: critic_in [T', B, A, c], actions [T', B, A]
  // -> [T', B, A, n].
  torch::Tensor q_values(nn::QCritic& critic, size_t i, const torch::Tensor& critic_in, const torch::Tensor& actions) {
    const int64_t n = num_actions(i);
    auto x = torch::cat({critic_in, rl::others_joint_actions(actions, n)}, -1);
    const auto s = x.sizes();
    return critic->outputs(x.reshape({s[0] * s[1], s[2], s[3]})).reshape({s[0], s[1], s[2], n});
  }

  static torch::Tensor taken(const torch::Tensor& q, const torch::Tensor& actions) {
    return q.gather(-1, actions.unsqueeze(-1)).squeeze(-1);
  }

  // Actions sampled from the current policy for actor inputs [..., B', A, d] -> [..., B', A].
  torch::Tensor sample_actions(size_t i, const torch::Tensor& actor_in) {
    const auto s = actor_in.sizes();
    auto flat = actor_in.reshape({-1, s[s.size() - 2], s[s.size() - 1]});
    auto sampled = models_[i]->policy(flat).sample();
    return sampled.reshape(std::vector<int64_t>(s.begin(), s.end() - 1));
  }

  StepStats update_group(size_t i, rl::GroupRollout& r) override {
    auto& model = models_[i];
    const int64_t steps = r.steps();

    // Steps 1-3: the critic's targets.
    torch::Tensor targets;
    {
      torch::NoGradGuard no_grad;
      auto rewards = normalized_rewards(i, r);
      auto next_actions = torch::cat({r.actions, sample_actions(i, r.last_actor_in).unsqueeze(0)}, 0);
      auto values_all = taken(q_values(targets_[i], i, r.critic_in, next_actions), next_actions);
      auto final_actions = sample_actions(i, r.final_actor_in);
      auto final_values = taken(q_values(targets_[i], i, r.final_critic_in, final_actions), final_actions);
      if (p_.standardise_returns) {
        values_all = to_returns(i, values_all);
        final_values = to_returns(i, final_values);
      }
      auto values = values_all.slice(0, 0, steps);
      auto next_values = rl::bootstrap_values(values_all, final_values, r.continues, r.truncated);
      targets = rl::gae_advantages(rewards, values, next_values, r.continues, p_.gamma, p_.td_lambda) + values;
      if (p_.standardise_returns) {
        auto& s = return_stats_[i];
        s->update(targets.reshape({-1, targets.size(-1)}));
        targets = ((targets.to(torch::kFloat64) - s->mean()) / torch::sqrt(s->var() + 1e-8)).to(torch::kFloat32);
      }
    }

    // Step 4: the critic's loss.
    auto q = q_values(critics_[i], i, r.critic_in.slice(0, 0, steps), r.actions);
    auto td = targets - taken(q, r.actions);
    auto value_loss = rl::masked_mean(td * td, r.active);

    // Steps 4 and 5 side by side when the learner has two threads (they share no parameter):
    // the critic's step, and the actor's, with the critic's values before its step.
    double critic_norm = 0, actor_norm = 0;
    torch::Tensor policy_loss, mean_entropy;
    auto critic_step = [&] {
      critic_norm = descend(*critic_optimizers_[i], value_loss, critics_[i]->parameters(), p_.max_grad_norm);
    };
    auto actor_step = [&] {
      const auto tba = r.actions.sizes();
      auto dist = rollout_policy(i, r);
      auto log_probs = dist.log_prob(r.actions.reshape({tba[0] * tba[1], tba[2]})).reshape(tba);
      auto entropy = dist.entropy().reshape(tba);
      auto probs = dist.probs().reshape({tba[0], tba[1], tba[2], -1});
      auto advantages = rl::counterfactual_advantages(q.detach(), probs.detach(), r.actions);
      policy_loss = -rl::masked_mean(advantages * log_probs, r.active);
      mean_entropy = rl::masked_mean(entropy, r.active);
      actor_norm = descend(*actor_optimizers_[i], policy_loss - p_.entropy_coef * mean_entropy,
                           model->actor_parameters(), p_.max_grad_norm);
    };
    side_by_side(critic_step, actor_step);

    // Step 6: target critic.
    double tau;
    if (target_due(p_.target_update, &tau)) rl::soft_update(*targets_[i], *critics_[i], tau);

    return {policy_loss.item<double>(), value_loss.item<double>(), mean_entropy.item<double>(), actor_norm, critic_norm};
  }

  // A critic output in standardised return space, mapped back to returns.
  torch::Tensor to_returns(size_t i, const torch::Tensor& x) {
    auto& s = return_stats_[i];
    return (x.to(torch::kFloat64) * torch::sqrt(s->var() + 1e-8) + s->mean()).to(torch::kFloat32);
  }

  const ComaParams p_;
  std::vector<nn::QCritic> critics_, targets_;
  std::vector<nn::RunningMeanStd> return_stats_;
};

}  // namespace

std::unique_ptr<OnPolicyLearner> make_coma(const LearnerSetup& setup, bool /*centralised_critic*/) {
  auto model = on_policy_model(setup.model, /*centralised_critic=*/true, /*value_norm=*/false);
  if (model.recurrent) {
    throw InputError("model.recurrent = true: covey's COMA is feed-forward (EPyMARL coma.yaml use_rnn False)");
  }
  // The group's own network is the actor only; COMA's critic is its own QCritic.
  model.critic = false;
  return std::make_unique<Coma>(setup, coma_table().resolve(setup.params), model);
}

}  // namespace covey::algos
