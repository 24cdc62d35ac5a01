// PPO for agent groups: IPPO (each agent's critic reads its own observation) and MAPPO (the critic
// reads the global state), Yu et al. 2022, "The Surprising Effectiveness of PPO in Cooperative
// Multi-Agent Games". Defaults follow the reference code, marlbenchmark/on-policy
// (onpolicy/config.py and algorithms/r_mappo/r_mappo.py); where covey departs, the ParamDef says so.
//
// One update, top to bottom:
//  1. Values of every collected step and of the step after the last (critic_in[T]), and of the
//     final observation of each truncated episode, under the critic as it is (no gradient).
//  2. GAE(lambda) advantages; value targets (returns) = advantages + values. Termination stops
//     the bootstrap, truncation bootstraps from the final observation (covey/rl/advantages.h).
//  3. Advantages standardised over the active agent-steps of the batch.
//  4. `epochs` passes over the batch in `minibatches` random minibatches of rows. Per minibatch:
//     clipped surrogate  L_pi = -mean(min(rho * A, clip(rho, 1 - eps, 1 + eps) * A)),
//     entropy bonus      L_pi -= entropy_coef * mean(H),
//     KL penalty         L_pi += beta * mean(KL(pi_old || pi)), only with kl_coef > 0: RLlib's PPO,
//                        beta starting at kl_coef, pi_old the acting policy of each row,
//     value loss         max(huber(R - V), huber(R - V_clipped)), V_clipped = V_old +
//                        clip(V - V_old, -eps, eps), on ValueNorm-normalised returns,
//     each mean taken over active agent-steps; actor and critic are separate networks with
//     separate Adam optimisers, each gradient clipped to max_grad_norm. The two steps share
//     nothing, so with train.learner_threads = 2 they run side by side (the same results).
//     With kernel_steps, a group that supports it computes each step's forward, losses and
//     gradients with hand-written kernels instead of LibTorch's autograd (actor_critic_kernels.h):
//     the same functions to float rounding, in a fraction of the time.
//  5. With the KL penalty: beta *= 1.5 when the last epoch's mean KL exceeded 2 kl_target, beta *= 0.5
//     when it stayed under kl_target / 2 (RLlib's update_kl). beta is learner state, saved with it.
#include <cmath>
#include <optional>

#include "covey/algos/actor_critic_kernels.h"
#include "covey/algos/on_policy.h"
#include "covey/algos/ppo.h"
#include "covey/core/error.h"
#include "covey/rl/advantages.h"
#include "covey/rl/losses.h"

namespace covey::algos {

const ParamTable<PpoParams>& ppo_table() {
  using P = PpoParams;
  static const auto table =
      ParamTable<P>()
          .real("lr", &P::lr, 5e-4, 1e-7, 1.0, "actor learning rate (on-policy config.py: lr 5e-4)")
          .real("critic_lr", &P::critic_lr, 5e-4, 1e-7, 1.0, "critic learning rate (config.py: critic_lr 5e-4)")
          .real("adam_eps", &P::adam_eps, 1e-5, 1e-12, 1.0, "Adam epsilon (config.py: opti_eps 1e-5)")
          .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (config.py: gamma 0.99)")
          .real("gae_lambda", &P::gae_lambda, 0.95, 0.0, 1.0, "GAE lambda (config.py: gae_lambda 0.95)")
          .integer("rollout_steps", &P::rollout_steps, 25, 1, 100000,
                   "steps collected per env before each update (config.py: episode_length 200; "
                   "the MPE scripts use 25)")
          .integer("epochs", &P::epochs, 15, 1, 1000, "passes over each batch (config.py: ppo_epoch 15)")
          .integer("minibatches", &P::minibatches, 1, 1, 100000, "minibatches per pass (config.py: num_mini_batch 1)")
          .real("clip", &P::clip, 0.2, 0.0, 10.0, "surrogate and value clip range (config.py: clip_param 0.2)")
          .real("entropy_coef", &P::entropy_coef, 0.01, 0.0, 10.0, "entropy bonus weight (config.py: entropy_coef 0.01)")
          .real("value_coef", &P::value_coef, 1.0, 0.0, 100.0, "value loss weight (config.py: value_loss_coef 1)")
          .real("max_grad_norm", &P::max_grad_norm, 10.0, 0.0, 1e9,
                "gradient norm clip, 0 = off (config.py: max_grad_norm 10)")
          .real("kl_coef", &P::kl_coef, 0.0, 0.0, 1e6,
                "initial weight of the adaptive KL penalty, 0 = none (the on-policy reference has none; "
                "RLlib's PPO, which CoPO's IPPO runs: kl_coeff 0.2); a group with it steps through "
                "LibTorch's autograd")
          .real("kl_target", &P::kl_target, 0.01, 1e-9, 1e6,
                "the KL the penalty's weight is adapted toward (RLlib's PPO: kl_target 0.01)")
          .boolean("clip_value", &P::clip_value, true, "clipped value loss (config.py: use_clipped_value_loss True)")
          .real("huber_delta", &P::huber_delta, 10.0, 0.0, 1e9,
                "Huber loss delta for the value loss, 0 = squared error (config.py: huber_delta 10; "
                "covey's Huber is symmetric, the reference's ignores errors below -delta)")
          .boolean("value_norm", &P::value_norm, true, "ValueNorm on the critic's targets (config.py: use_valuenorm True)")
          .boolean("normalize_advantages", &P::normalize_advantages, true,
                   "standardise advantages per batch (r_mappo.py does)")
          .choice("reward_norm", &P::reward_norm, "none", reward_norm_choices(),
                  "reward normalisation: none, standardise (running mean and std), scale (running std of the "
                  "discounted return) (the reference has none)")
          .integer("chunk_length", &P::chunk_length, 10, 1, 100000,
                   "recurrent models: minibatches are sequences of this many steps, each started "
                   "from its stored hidden state (config.py: data_chunk_length 10); rollout_steps "
                   "must be a multiple of it")
          .boolean("kernel_steps", &P::kernel_steps, true,
                   "minibatch steps through hand-written kernels (sgemm MLPs, the losses' gradients by "
                   "hand) for groups that support them: feed-forward, shared parameters, Discrete "
                   "actions, on the CPU; false: LibTorch's autograd (covey's own; the same losses to "
                   "float rounding, docs/results/performance.md)");
  return table;
}

torch::Tensor ppo_policy_loss(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                              const torch::Tensor& advantages, const torch::Tensor& active, double clip) {
  return -rl::masked_mean(rl::clipped_surrogate(log_probs, old_log_probs, advantages, clip), active);
}

torch::Tensor ppo_value_loss(const torch::Tensor& values, const torch::Tensor& old_values, const torch::Tensor& targets,
                             const torch::Tensor& active, double clip, double huber_delta, bool clip_value) {
  return rl::masked_mean(
      rl::value_error(values, old_values, targets, clip_value ? clip : rl::kNoValueClip, huber_delta), active);
}

namespace {

class Ppo final : public OnPolicyLearner {
 public:
  Ppo(const LearnerSetup& setup, const PpoParams& p, const nn::ActorCriticOptions& model)
      : OnPolicyLearner(setup, model, parse_reward_norm(p.reward_norm), p.gamma), p_(p) {
    if (model.recurrent && p_.rollout_steps % p_.chunk_length != 0) {
      throw InputError("[algo_params] rollout_steps=" + std::to_string(p_.rollout_steps) +
                       " must be a multiple of chunk_length=" + std::to_string(p_.chunk_length) +
                       " for a recurrent model");
    }
    for (auto& m : models_) {
      actor_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          m->actor_parameters(), torch::optim::AdamOptions(p_.lr).eps(p_.adam_eps)));
      critic_optimizers_.push_back(std::make_unique<torch::optim::Adam>(
          m->critic_parameters(), torch::optim::AdamOptions(p_.critic_lr).eps(p_.adam_eps)));
      kernels_.push_back(p_.kernel_steps && p_.kl_coef == 0.0 && ActorCriticKernels::supports(m)
                             ? std::make_unique<ActorCriticKernels>(m)
                             : nullptr);
      if (p_.kl_coef > 0.0) {
        kl_coefs_.push_back(extra_.register_buffer("kl_coef/" + group_name(kl_coefs_.size()),
                                                   torch::full({}, p_.kl_coef, torch::kFloat64)));
      }
    }
  }

  int64_t rollout_steps() const override { return p_.rollout_steps; }
  // The configured minibatches (a batch of fewer rows than minibatches makes fewer).
  int64_t gradient_steps_per_update() const override { return p_.epochs * p_.minibatches; }

  std::vector<std::string> stat_names() const override {
    auto names = per_group({"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "actor_grad_norm",
                            "critic_grad_norm"});
    if (p_.kl_coef > 0.0) {
      for (auto& name : per_group({"kl", "kl_coef"})) names.push_back(std::move(name));
    }
    return names;
  }

  std::map<std::string, double> update(std::vector<rl::GroupRollout>& rollouts) override {
    std::map<std::string, double> stats;
    for (size_t i = 0; i < models_.size(); ++i) update_group(i, rollouts[i], stats);
    return stats;
  }

 private:
  void update_group(size_t i, rl::GroupRollout& r, std::map<std::string, double>& stats) {
    auto& model = models_[i];
    const int64_t steps = r.steps();
    const double clip = p_.clip;

    // 1-3: values, advantages, returns.
    torch::Tensor old_values_out, advantages, returns;
    {
      ProfileScope part(profile_, "update: values and advantages");
      torch::NoGradGuard no_grad;
      auto values_out = critic_values(model, r.critic_in, r.critic_h);  // [T + 1, B, A]
      auto values = model->values(values_out);
      auto final_values = model->values(critic_values(model, r.final_critic_in, r.final_critic_h));
      auto rewards = normalized_rewards(i, r);
      auto next_values = rl::bootstrap_values(values, final_values, r.continues, r.truncated);
      auto current = values.slice(0, 0, steps);
      advantages = rl::gae_advantages(rewards, current, next_values, r.continues, p_.gamma, p_.gae_lambda);
      returns = advantages + current;
      old_values_out = values_out.slice(0, 0, steps);
      if (p_.normalize_advantages) advantages = rl::standardize_advantages(advantages, r.active);
    }

    // 4: epochs of minibatches: rows of (time, env, agent) for MLPs; for recurrent models, whole
    // sequences of chunk_length steps, each unrolled from its stored hidden state.
    const bool recurrent = model->recurrent();
    const int64_t chunk = recurrent ? p_.chunk_length : 1;
    auto layout = [&](const torch::Tensor& x) { return recurrent ? model->as_sequences(x, chunk) : model->as_rows(x); };
    const int64_t batch_dim = recurrent ? 1 : 0;  // the dimension minibatches index
    auto actor_in = layout(r.actor_in);
    auto critic_in = layout(r.critic_in.slice(0, 0, steps));
    auto actions = layout(r.actions);
    auto mask = r.action_mask.defined() ? layout(r.action_mask) : torch::Tensor();
    auto old_log_probs = layout(r.log_probs);
    auto adv = layout(advantages);
    auto ret = layout(returns);
    auto old_v = layout(old_values_out);
    auto active = layout(r.active);
    torch::Tensor continues, actor_h0, critic_h0;
    if (recurrent) {
      continues = layout(r.continues);
      actor_h0 = layout(r.actor_h)[0];
      critic_h0 = layout(r.critic_h.slice(0, 0, steps))[0];
    }
    const int64_t rows = actor_in.size(batch_dim);
    const int64_t minibatches = std::min<int64_t>(p_.minibatches, rows);
    // The KL penalty's reference: the policy before this update's first step is the one that acted.
    const bool kl_penalty = p_.kl_coef > 0.0;
    torch::Tensor old_dist;
    if (kl_penalty) {
      torch::NoGradGuard no_grad;
      old_dist = (recurrent ? model->unroll_policy(actor_in, mask, actor_h0, continues) : model->policy(actor_in, mask))
                     .parameters();
    }
    const double beta = kl_penalty ? kl_coefs_[i].item<double>() : 0.0;

    double sums[7] = {0, 0, 0, 0, 0, 0, 0};
    double last_epoch_kl = 0.0;
    int64_t count = 0;
    for (int64_t epoch = 0; epoch < p_.epochs; ++epoch) {
      const bool last_epoch = epoch == p_.epochs - 1;
      auto perm = torch::randperm(rows, torch::TensorOptions().dtype(torch::kInt64).device(actor_in.device()));
      for (int64_t m = 0; m < minibatches; ++m) {
        auto idx = perm.slice(0, rows * m / minibatches, rows * (m + 1) / minibatches);
        auto pick = [&](const torch::Tensor& x) { return x.index_select(batch_dim, idx); };
        const auto mb_active = pick(active);  // both steps read it
        // The actor's and the critic's steps share no parameter and no graph, so they run side by
        // side when the learner has two threads, each writing only its own sums.
        auto actor_step = [&] {
          std::optional<ProfileScope> forward(std::in_place, profile_, "update: minibatch forward");
          auto mb_mask = mask.defined() ? pick(mask) : torch::Tensor();
          if (kernels_[i]) {
            const auto f = kernels_[i]->surrogate_forward(pick(actor_in), mb_mask, pick(actions), pick(old_log_probs),
                                                          pick(adv), mb_active, clip, p_.entropy_coef);
            forward.reset();
            {
              ProfileScope backward(profile_, "update: backward");
              kernels_[i]->actor_backward();
            }
            sums[5] += apply_gradients(*actor_optimizers_[i], model->actor_parameters(), p_.max_grad_norm, true);
            sums[0] += f.policy_loss;
            sums[2] += f.entropy;
            sums[3] += f.approx_kl;
            sums[4] += f.clip_fraction;
            return;
          }
          auto dist = recurrent ? model->unroll_policy(pick(actor_in), mb_mask, actor_h0.index_select(0, idx),
                                                       pick(continues))
                                : model->policy(pick(actor_in), mb_mask);
          auto log_probs = dist.log_prob(pick(actions));
          auto mb_old = pick(old_log_probs);
          auto entropy = rl::masked_mean(dist.entropy(), mb_active);
          auto policy_loss = ppo_policy_loss(log_probs, mb_old, pick(adv), mb_active, clip);
          auto actor_loss = policy_loss - p_.entropy_coef * entropy;
          if (kl_penalty) {
            auto kl = rl::masked_mean(nn::ActionDistribution::from_parameters(pick(old_dist), dist.discrete()).kl(dist),
                                      mb_active);
            actor_loss = actor_loss + beta * kl;
            if (last_epoch) last_epoch_kl += kl.item<double>();
          }
          forward.reset();
          sums[5] += descend(*actor_optimizers_[i], actor_loss, model->actor_parameters(), p_.max_grad_norm);

          ProfileScope statistics(profile_, "update: statistics");
          torch::NoGradGuard no_grad;
          auto log_ratio = log_probs - mb_old;
          auto ratio = torch::exp(log_ratio);
          sums[0] += policy_loss.item<double>();
          sums[2] += entropy.item<double>();
          sums[3] += rl::masked_mean((ratio - 1.0) - log_ratio, mb_active).item<double>();  // KL estimate k3
          sums[4] += rl::masked_mean(((ratio - 1.0).abs() > clip).to(torch::kFloat32), mb_active).item<double>();
        };
        auto critic_step = [&] {
          std::optional<ProfileScope> forward(std::in_place, profile_, "update: minibatch forward");
          auto mb_ret = pick(ret);
          torch::Tensor target = mb_ret;
          if (model->options().value_norm) {
            model->value_norm()->update(mb_ret);
            target = model->value_norm()->normalize(mb_ret);
          }
          if (kernels_[i]) {
            kernels_[i]->critic_values(pick(critic_in));
            sums[1] += kernels_[i]->value_loss(pick(old_v), target, mb_active, p_.clip_value ? clip : rl::kNoValueClip,
                                               p_.huber_delta, p_.value_coef);
            forward.reset();
            {
              ProfileScope backward(profile_, "update: backward");
              kernels_[i]->critic_backward();
            }
            sums[6] += apply_gradients(*critic_optimizers_[i], model->critic_parameters(), p_.max_grad_norm, true);
            return;
          }
          auto values = recurrent
                            ? model->unroll_value(pick(critic_in), critic_h0.index_select(0, idx), pick(continues))
                            : model->value(pick(critic_in));
          auto value_loss =
              ppo_value_loss(values, pick(old_v), target, mb_active, clip, p_.huber_delta, p_.clip_value);
          forward.reset();
          sums[6] += descend(*critic_optimizers_[i], p_.value_coef * value_loss, model->critic_parameters(),
                             p_.max_grad_norm);
          sums[1] += value_loss.item<double>();
        };
        side_by_side(actor_step, critic_step);
        ++count;
      }
    }
    const char* names[7] = {"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction",
                            "actor_grad_norm", "critic_grad_norm"};
    for (int s = 0; s < 7; ++s) stats[std::string(names[s]) + "/" + group_name(i)] = sums[s] / count;
    if (kl_penalty) {
      // 5: RLlib's update_kl on the last epoch's mean.
      const double kl = last_epoch_kl / minibatches;
      double next = beta;
      if (kl > 2.0 * p_.kl_target) next *= 1.5;
      else if (kl < 0.5 * p_.kl_target) next *= 0.5;
      kl_coefs_[i].fill_(next);
      stats["kl/" + group_name(i)] = kl;
      stats["kl_coef/" + group_name(i)] = beta;
    }
  }

  const PpoParams p_;
  std::vector<std::unique_ptr<ActorCriticKernels>> kernels_;  // per group; null where LibTorch's autograd steps
  std::vector<torch::Tensor> kl_coefs_;  // per group with the KL penalty: beta, a buffer of extra_
};

}  // namespace

std::unique_ptr<OnPolicyLearner> make_ppo(const LearnerSetup& setup, bool centralised_critic) {
  const PpoParams p = ppo_table().resolve(setup.params);
  return std::make_unique<Ppo>(setup, p, on_policy_model(setup.model, centralised_critic, p.value_norm));
}

}  // namespace covey::algos
