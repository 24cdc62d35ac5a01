// The MADDPG family of actor-critics for agent teams on replay: MADDPG (Lowe et al. 2017), DDPG
// (Lillicrap et al. 2016), MATD3 (Ackermann et al. 2019, TD3's fixes of Fujimoto et al. 2018) and
// MASAC (MADDPG's critics with SAC's soft, stochastic actors, Haarnoja et al. 2018). Defaults
// follow marlbenchmark/off-policy (the MADDPG, MATD3 and MASAC of one code base,
// offpolicy/config.py); the Discrete-action rules follow EPyMARL's MADDPG (maddpg_controller.py,
// maddpg_learner.py). Where covey departs, the ParamDef or docs/off_policy.md says so.
//
// Networks, per learning group: an actor (a GroupActorCritic without a critic; Box outputs
// squashed onto the Box by tanh, Discrete outputs are logits) and a critic (nn::QCritic, two
// heads for MATD3 and MASAC), each with a target copy. Agent i's critic input is
//   MADDPG, MATD3, MASAC: the context (the global state, or with critic_input = "observations"
//                  every learning agent's observation) and every learning agent's action
//   DDPG:          agent i's own observation and own action
// with agent i's one-hot appended when one network serves the group (agent_id). Actions enter
// as sent to the env (Box) or one-hot (Discrete). Each group has its own variant and
// hyperparameters in a mixed team (covey/algos/maddpg.h); the replay's keys are the team's.
// Scripted groups are part of the environment to the critics: their actions are not inputs
// (they cannot be known at a target's next state). A value-based group of a mixed team is a
// learning group the family does not train: its stored actions are inputs, and its next action in
// a target is its own target policy's (OffPolicyLearner::target_actions, the greedy action of its
// target network).
//
// Acting (explore): Box, the actor's action plus Gaussian noise of exploration_std half-ranges,
// clipped to the Box (MASAC: a draw of its squashed Gaussian); Discrete, a Gumbel-softmax draw (a
// sample of softmax(logits)). Evaluation and deployment act deterministically: the actor's
// action (MASAC: the squashed mean), or the argmax of its logits.
//
// One update, top to bottom:
//  1. batch_size transitions drawn uniformly from the replay, with n-step returns and discounts
//     (0 after a termination; a truncated episode bootstraps from its final observation unless
//     time_limit_bootstrap = false).
//  2. Target actions at the next observations from the target actors: Box, the action (MATD3:
//     plus clipped Gaussian noise, target policy smoothing); Discrete, the argmax one-hot (MATD3:
//     a Gumbel-softmax draw). MASAC draws them from its current policies instead, with their
//     log-probabilities.
//  3. Per group, per agent: y = G + d * V', V' = min_k Q'_k(x', a') (one head but for MATD3 and
//     MASAC; MASAC subtracts alpha log pi(a'_i | o'_i)), and the critic loss sum_k mean over active
//     agents of (Q_k(x, a) - y)^2; one Adam step on the critic, its gradient norm clipped to
//     max_grad_norm.
//  4. Every policy_delay-th update (but MATD3: every update), per group: each agent's action is
//     replaced by its actor's (Box: the action itself; Discrete: a straight-through Gumbel-softmax
//     draw; MASAC: a reparameterised draw), the others' kept as sampled (Lowe et al., Algorithm 1),
//     and the actor loss is -mean over active agents of Q_1 (plus logit_reg * mean(logits^2) on
//     Discrete groups); MASAC's is mean of alpha log pi - min_k Q_k. One Adam step on the actor,
//     clipped the same way.
//  5. MASAC: one Adam step on log alpha, whose loss -mean log_alpha (log pi + target entropy)
//     raises the temperature while the policy's entropy is below the target.
//  6. Target networks: on those updates a Polyak average with tau = target_update (at most 1);
//     with target_update above 1, a hard copy every target_update updates.
#include "covey/algos/maddpg.h"

#include <stdexcept>

#include "covey/algos/value_based.h"
#include "covey/core/error.h"
#include "covey/nn/q_critic.h"
#include "covey/policy/acting.h"
#include "covey/rl/deterministic_policy.h"
#include "covey/rl/distributional.h"
#include "covey/rl/losses.h"
#include "covey/rl/q_learning.h"
#include "covey/rl/soft_actor_critic.h"

namespace covey::algos {

const ParamTable<MaddpgParams>& maddpg_table(MaddpgVariant variant) {
  auto make = [](MaddpgVariant v) {
    using P = MaddpgParams;
    ParamTable<P> t;
    // MAD4PG's defaults are Mava's (mava/systems/tf/mad4pg/system.py), the others marlbenchmark's.
    const bool d4pg = v == MaddpgVariant::kMad4pg;
    t.real("actor_lr", &P::actor_lr, d4pg ? 1e-4 : 5e-4, 1e-7, 1.0,
           d4pg ? "actor Adam learning rate (Mava MAD4PG 1e-4)" : "actor Adam learning rate (marlbenchmark/off-policy lr 5e-4)")
        .real("critic_lr", &P::critic_lr, d4pg ? 1e-4 : 5e-4, 1e-7, 1.0,
              d4pg ? "critic Adam learning rate (Mava MAD4PG 1e-4)"
                   : "critic Adam learning rate (marlbenchmark/off-policy lr 5e-4)")
        .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (marlbenchmark and Mava: 0.99)")
        .real("max_grad_norm", &P::max_grad_norm, 10.0, 0.0, 1e9,
              "gradient norm clip of each network, 0 = off (marlbenchmark max_grad_norm 10)")
        .integer("buffer_size", &P::buffer_size, d4pg ? 1000000 : 125000, 1, 100000000,
                 d4pg ? "replay capacity in transitions (Mava max_replay_size 1e6)"
                      : "replay capacity in transitions (marlbenchmark buffer_size 5000 episodes: 125000 transitions "
                        "of MPE's 25-step episodes)")
        .integer("batch_size", &P::batch_size, d4pg ? 256 : 800, 1, 1000000,
                 d4pg ? "transitions per update (Mava batch_size 256)"
                      : "transitions per update (marlbenchmark batch_size 32 episodes: 800 transitions on MPE)")
        .integer("learning_starts", &P::learning_starts, d4pg ? 1000 : 800, 1, 100000000,
                 d4pg ? "transitions stored before the first update (Mava min_replay_size 1000)"
                      : "transitions stored before the first update (one batch; marlbenchmark first plays 5 "
                        "episodes of uniform random actions, covey explores with the initial actor from the start)")
        .integer("n_step", &P::n_step, d4pg ? 5 : 1, 1, 1000,
                 d4pg ? "n-step returns (Mava MAD4PG n_step 5)" : "n-step returns (MADDPG and TD3: 1-step targets)")
        .real("updates_per_step", &P::updates_per_step, 1.0, 1e-6, 1000.0,
              d4pg ? "gradient updates per vector step of all envs (Mava samples_per_insert 32 with batch 256: "
                     "num_envs / 8)"
                   : "gradient updates per vector step of all envs")
        .real("target_update", &P::target_update, d4pg ? 100.0 : 0.005, 1e-6, 1e9,
              d4pg ? "above 1: hard target copy every this many updates (Mava target_update_period 100); at most 1: "
                     "Polyak tau per actor update"
                   : "at most 1: Polyak tau per actor update (marlbenchmark tau 0.005); above 1: hard target copy "
                     "every this many updates (EPyMARL's MADDPG: 200)");
    if (v != MaddpgVariant::kMasac) {
      t.real("exploration_std", &P::exploration_std, d4pg ? 0.3 : 0.1, 0.0, 10.0,
             d4pg ? "Box groups: Gaussian exploration noise in half-ranges of the Box (Mava sigma 0.3 on [-1, 1])"
                  : "Box groups: Gaussian exploration noise in half-ranges of the Box (marlbenchmark act_noise_std "
                    "0.1 on actions in [-1, 1])")
          .real("logit_reg", &P::logit_reg, 1e-3, 0.0, 10.0,
                "Discrete groups: weight of mean(logits^2) in the actor loss (EPyMARL's MADDPG reg 1e-3)");
    }
    if (v != MaddpgVariant::kDdpg) {
      t.choice("critic_input", &P::critic_input, "state", {"state", "observations"},
               "what each centralised critic sees besides the actions: the env's global state, or every learning "
               "agent's observation (Lowe et al.: all observations; on MPE the state is them)");
    }
    if (v == MaddpgVariant::kMatd3) {
      t.integer("policy_delay", &P::policy_delay, 2, 1, 1000,
                "critic updates per actor and target update (TD3 policy_freq 2; marlbenchmark actor_update_interval 2)")
          .real("target_noise", &P::target_noise, 0.2, 0.0, 10.0,
                "target policy smoothing noise std on Box groups, in half-ranges (TD3 policy_noise 0.2)")
          .real("target_noise_clip", &P::target_noise_clip, 0.5, 0.0, 10.0,
                "the smoothing noise's clip, in half-ranges (TD3 noise_clip 0.5)");
    }
    if (d4pg) {
      t.integer("atoms", &P::atoms, 51, 2, 10000, "atoms of the categorical critic (Mava, D4PG: 51)")
          .real("v_min", &P::v_min, -150.0, -1e9, 1e9,
                "the lowest atom: set it per task, near the lowest discounted return (Mava's first default -150)")
          .real("v_max", &P::v_max, 150.0, -1e9, 1e9, "the highest atom (Mava's first default 150)");
    }
    t.boolean("time_limit_bootstrap", &P::time_limit_bootstrap, true,
              "a target at a time limit bootstraps from the final observation; false values it as a termination")
        .boolean("checkpoint_replay", &P::checkpoint_replay, true,
                 "checkpoints hold the replay buffer (exact resume); false keeps them small");
    return t;
  };
  static const ParamTable<MaddpgParams> maddpg = make(MaddpgVariant::kMaddpg),
                                                 ddpg = make(MaddpgVariant::kDdpg),
                                                 matd3 = make(MaddpgVariant::kMatd3),
                                                 masac = make(MaddpgVariant::kMasac),
                                                 mad4pg = make(MaddpgVariant::kMad4pg);
  switch (variant) {
    case MaddpgVariant::kDdpg: return ddpg;
    case MaddpgVariant::kMatd3: return matd3;
    case MaddpgVariant::kMasac: return masac;
    case MaddpgVariant::kMad4pg: return mad4pg;
    case MaddpgVariant::kMaddpg: break;
  }
  return maddpg;
}

MaddpgVariant parse_maddpg_variant(const std::string& name) {
  if (name == "maddpg") return MaddpgVariant::kMaddpg;
  if (name == "ddpg") return MaddpgVariant::kDdpg;
  if (name == "matd3") return MaddpgVariant::kMatd3;
  if (name == "masac") return MaddpgVariant::kMasac;
  if (name == "mad4pg") return MaddpgVariant::kMad4pg;
  throw InputError("'" + name + "' is not an algorithm of the MADDPG family (maddpg, ddpg, matd3, masac, mad4pg)");
}

const std::vector<std::string>& maddpg_team_keys() {
  static const std::vector<std::string> keys = {"gamma",    "buffer_size",      "batch_size",           "learning_starts",
                                                "n_step",   "updates_per_step", "time_limit_bootstrap", "checkpoint_replay"};
  return keys;
}

namespace {

std::string variant_name(MaddpgVariant v) {
  switch (v) {
    case MaddpgVariant::kDdpg: return "ddpg";
    case MaddpgVariant::kMatd3: return "matd3";
    case MaddpgVariant::kMasac: return "masac";
    case MaddpgVariant::kMad4pg: return "mad4pg";
    case MaddpgVariant::kMaddpg: break;
  }
  return "maddpg";
}

class MaddpgFamily final : public OffPolicyLearner {
 public:
  MaddpgFamily(const LearnerSetup& setup, MaddpgVariant variant, const MaddpgParams& p,
                  const AgentNetworkParams& m, OffPolicyLearner* others)
      : setup_(setup), p_(p), agent_id_(m.agent_id), others_(others) {
    schedule_ = {p.buffer_size, p.batch_size, p.learning_starts, p.updates_per_step, p.checkpoint_replay};
    const EnvSpec& spec = setup.spec;
    // Each group's variant and hyperparameters; the replay's keys are the team's.
    std::vector<MaddpgVariant> variants;
    std::vector<MaddpgParams> params;
    std::vector<bool> foreign;
    size_t foreign_models = 0;
    for (size_t i = 0; i < setup.learning_groups.size(); ++i) {
      const bool own = i < setup.group_algos.size();
      foreign.push_back(own && !is_maddpg_family(setup.group_algos[i]));
      if (foreign.back()) {
        if (others == nullptr) {
          throw std::logic_error("group " + spec.groups[setup.learning_groups[i]].name + " learns with " +
                                 setup.group_algos[i] + ", and no other learner was given");
        }
        variants.push_back(variant);
        params.push_back(p);
        continue;
      }
      variants.push_back(own ? parse_maddpg_variant(setup.group_algos[i]) : variant);
      params.push_back(own ? maddpg_table(variants.back()).resolve(setup.group_params[i]) : p);
      const ParamValues& values = own ? setup.group_params[i] : setup.params;
      for (const auto& key : maddpg_team_keys()) {
        if (values.text(key) != setup.params.text(key)) {
          throw InputError("[groups." + spec.groups[setup.learning_groups[i]].name + ".algo_params] " + key + " = " +
                           values.text(key) + ": the team shares one replay, so " + key +
                           " is the run's [algo_params] value (" + setup.params.text(key) + ")");
        }
      }
    }
    // The device and dtype the bounds, the atoms and the temperature take.
    const torch::Tensor on_device = torch::zeros({1}, torch::TensorOptions().device(setup.device));
    int64_t joint_actions = 0, all_obs = 0;
    for (int g : setup.learning_groups) {
      const AgentGroup& group = spec.groups[g];
      joint_actions += group.num_agents() * action_width(group);
      all_obs += group.num_agents() * group.obs_size();
    }
    for (size_t i = 0; i < setup.learning_groups.size(); ++i) {
      if (foreign[i]) {
        Networks n;
        n.foreign_model = foreign_models++;
        nets_.push_back(std::move(n));
        continue;
      }
      own_.push_back(i);
      const AgentGroup& group = spec.groups[setup.learning_groups[i]];
      const MaddpgVariant v = variants[i];
      const bool central = v != MaddpgVariant::kDdpg;
      if (group.has_action_mask) {
        throw InputError(variant_name(v) + " does not take action masks yet, and group " + group.name + " of " +
                         spec.name + " has one");
      }
      if (central && params[i].critic_input == "state" && spec.state_size() == 0) {
        throw InputError(variant_name(v) + ": " + spec.name +
                         " has no global state; set algo_params.critic_input = \"observations\"");
      }
      const int64_t context = params[i].critic_input == "state" ? spec.state_size() : all_obs;
      nn::ActorCriticOptions o;
      set_network_body(m, o);
      o = for_group(o, spec, group);
      o.value_norm = false;
      o.critic = false;
      o.bounded = true;
      nn::QCriticOptions q;
      q.num_agents = group.num_agents();
      q.in = (central ? context + joint_actions : group.obs_size() + action_width(group)) +
             (agent_id_ ? group.num_agents() : 0);
      q.hidden = m.hidden;
      q.layers = m.layers;
      q.activation = nn::parse_activation(m.activation);
      q.input_layer_norm = m.layer_norm;
      q.share_parameters = m.share_parameters;
      q.heads = v == MaddpgVariant::kMatd3 || v == MaddpgVariant::kMasac ? 2 : 1;
      if (v == MaddpgVariant::kMad4pg) {
        if (!(params[i].v_min < params[i].v_max)) {
          throw InputError("mad4pg: algo_params.v_min = " + std::to_string(params[i].v_min) + " must be below v_max = " +
                           std::to_string(params[i].v_max));
        }
        q.out = params[i].atoms;
      }
      Networks n;
      n.variant = v;
      n.p = params[i];
      n.actor = nn::GroupActorCritic(o);
      n.actor_target = nn::GroupActorCritic(o);
      n.critic = nn::QCritic(q);
      n.critic_target = nn::QCritic(q);
      n.actor->to(setup.device);
      n.actor_target->to(setup.device);
      n.critic->to(setup.device);
      n.critic_target->to(setup.device);
      rl::soft_update(*n.actor_target, *n.actor, 1.0);
      rl::soft_update(*n.critic_target, *n.critic, 1.0);
      n.actor_optimizer =
          std::make_unique<torch::optim::Adam>(n.actor->parameters(), torch::optim::AdamOptions(n.p.actor_lr));
      n.critic_optimizer =
          std::make_unique<torch::optim::Adam>(n.critic->parameters(), torch::optim::AdamOptions(n.p.critic_lr));
      if (!group.action_space.is_discrete()) {
        n.box = rl::box_bounds(group.action_space, on_device);
      }
      if (v == MaddpgVariant::kMad4pg) {
        n.support = rl::atom_support(n.p.v_min, n.p.v_max, n.p.atoms, on_device);
      }
      if (v == MaddpgVariant::kMasac) {
        // The temperature alpha = exp(log_alpha), from 1 (marlbenchmark), learned at the actor's rate.
        n.log_alpha = torch::zeros_like(on_device).requires_grad_(true);
        n.alpha_optimizer = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{n.log_alpha},
                                                                 torch::optim::AdamOptions(n.p.actor_lr));
        n.entropy_target = rl::target_entropy(group.action_space.is_discrete(), action_width(group));
      }
      nets_.push_back(std::move(n));
    }
    updates_ = torch::zeros({1}, torch::kInt64);
  }

  const ReplaySchedule& schedule() const override { return schedule_; }
  std::vector<std::string> stat_names() const override {
    std::vector<std::string> names;
    for (size_t i : own_) {
      for (const char* s : {"critic_loss", "actor_loss", "q_taken", "target", "critic_grad_norm", "actor_grad_norm"}) {
        names.push_back(std::string(s) + "/" + group_name(i));
      }
      if (nets_[i].variant == MaddpgVariant::kMasac) names.push_back("alpha/" + group_name(i));
    }
    return names;
  }
  size_t num_models() const override { return own_.size(); }
  nn::GroupActorCritic& model(size_t i) override { return nets_[own_[i]].actor; }

  // The actions the targets of step 2 take: the target actor's (its argmax on Discrete; MASAC:
  // a draw of its current policy), without MATD3's smoothing noise.
  torch::Tensor target_actions(size_t model, const torch::Tensor& obs, const torch::Tensor& /*mask*/) override {
    const size_t i = own_[model];
    torch::NoGradGuard no_grad;
    if (nets_[i].variant == MaddpgVariant::kMasac) {
      const auto action = policy_sample(i, obs).action;
      return discrete(i) ? action.argmax(-1) : action;
    }
    auto& target = nets_[i].actor_target;
    auto y = target->actor_output(target->actor_input(obs));
    return discrete(i) ? y.argmax(-1) : y;
  }

  std::vector<torch::Tensor> explore(VectorEnv& env, int64_t /*env_steps*/) override {
    std::vector<torch::Tensor> out;
    for (size_t i : own_) {
      const int g = setup_.learning_groups[i];
      torch::InferenceMode inference;
      auto& actor = nets_[i].actor;
      auto in = actor->actor_input(policy::obs_tensor(env, g, setup_.device));
      torch::Tensor actions;
      if (discrete(i)) {
        actions = rl::gumbel_softmax_hard(actor->actor_output(in), 1.0).argmax(-1);
      } else if (nets_[i].variant == MaddpgVariant::kMasac) {
        actions = rl::tanh_gaussian_sample(actor->actor_unsquashed_output(in), actor->log_std(), nets_[i].box).action;
      } else {
        actions = rl::gaussian_exploration(actor->actor_output(in), nets_[i].box, nets_[i].p.exploration_std);
      }
      policy::write_actions(env, g, actions);
      out.push_back(actions);
    }
    return out;
  }

  std::map<std::string, double> update(const rl::TransitionReplay& replay) override {
    // 1. The batch, and its actions as the critics read them.
    const rl::ReplayBatch batch = sample_batch(replay, p_);
    std::vector<torch::Tensor> taken, obs, next_obs;
    for (size_t i = 0; i < nets_.size(); ++i) {
      taken.push_back(encode(i, batch.groups[i].actions));
      obs.push_back(batch.groups[i].obs);
      next_obs.push_back(batch.groups[i].next_obs);
    }
    // 2. Target actions at the next observations (MASAC: drawn from the current policies, with
    // their log-probabilities).
    std::vector<torch::Tensor> next_actions, next_log_probs(nets_.size());
    {
      torch::NoGradGuard no_grad;
      for (size_t i = 0; i < nets_.size(); ++i) {
        if (!nets_[i].actor) {
          next_actions.push_back(
              encode(i, others_->target_actions(nets_[i].foreign_model, next_obs[i], batch.groups[i].next_mask)));
          continue;
        }
        if (nets_[i].variant == MaddpgVariant::kMasac) {
          const rl::PolicySample sample = policy_sample(i, next_obs[i]);
          next_actions.push_back(sample.action);
          next_log_probs[i] = sample.log_prob;
          continue;
        }
        auto& target = nets_[i].actor_target;
        auto y = target->actor_output(target->actor_input(next_obs[i]));
        const bool smooth = nets_[i].variant == MaddpgVariant::kMatd3;
        if (discrete(i)) {
          next_actions.push_back(smooth ? rl::gumbel_softmax_hard(y, 1.0) : rl::greedy_one_hot(y));
        } else {
          next_actions.push_back(smooth ? rl::smoothed_target_actions(y, nets_[i].box, nets_[i].p.target_noise,
                                                                      nets_[i].p.target_noise_clip)
                                        : y);
        }
      }
    }
    std::map<std::string, double> stats;
    // 3. The critics.
    for (size_t i : own_) {
      const auto& b = batch.groups[i];
      Networks& n = nets_[i];
      torch::Tensor loss, q_mean, target_mean;
      if (n.variant == MaddpgVariant::kMad4pg) {
        // The projected target distribution and the cross-entropy to it.
        torch::Tensor target;
        {
          torch::NoGradGuard no_grad;
          auto next_logits = n.critic_target->outputs(critic_input(i, next_obs, batch.next_state, next_actions)).select(2, 0);
          target = rl::categorical_projection(torch::softmax(next_logits, -1), b.returns, b.discounts, n.p.v_min, n.p.v_max);
        }
        auto logits = n.critic->outputs(critic_input(i, obs, batch.state, taken)).select(2, 0);
        loss = rl::masked_mean(-(target * torch::log_softmax(logits, -1)).sum(-1), b.active);
        q_mean = rl::masked_mean(rl::distribution_mean(logits.detach(), n.support), b.active);
        target_mean = rl::masked_mean((target * n.support).sum(-1), b.active);
      } else {
        torch::Tensor y;
        {
          torch::NoGradGuard no_grad;
          auto next_q = n.critic_target->forward(critic_input(i, next_obs, batch.next_state, next_actions));
          auto next_value = std::get<0>(next_q.min(-1));
          if (n.variant == MaddpgVariant::kMasac) next_value = next_value - alpha(i) * next_log_probs[i];
          y = rl::td_targets(b.returns, b.discounts, next_value);
        }
        auto q = n.critic->forward(critic_input(i, obs, batch.state, taken));
        loss = torch::zeros({}, q.options());
        for (int64_t k = 0; k < q.size(-1); ++k) {
          auto error = q.select(-1, k) - y;
          loss = loss + rl::masked_mean(error * error, b.active);
        }
        q_mean = rl::masked_mean(q.select(-1, 0).detach(), b.active);
        target_mean = rl::masked_mean(y, b.active);
      }
      n.critic_optimizer->zero_grad();
      loss.backward();
      const std::string g = "/" + group_name(i);
      stats["critic_grad_norm" + g] = rl::clip_grad_norm(n.critic->parameters(), n.p.max_grad_norm);
      n.critic_optimizer->step();
      stats["critic_loss" + g] = loss.item<double>();
      stats["q_taken" + g] = q_mean.item<double>();
      stats["target" + g] = target_mean.item<double>();
    }
    const int64_t updates = updates_.item<int64_t>() + 1;
    updates_.fill_(updates);
    // 4. The actors, each agent's own action replaced by its actor's.
    for (size_t i : own_) {
      const auto& b = batch.groups[i];
      Networks& n = nets_[i];
      if (updates % n.p.policy_delay != 0) continue;
      torch::Tensor loss, log_prob;
      if (n.variant == MaddpgVariant::kMasac) {
        const rl::PolicySample own = policy_sample(i, obs[i]);
        auto q = std::get<0>(n.critic->forward(critic_input(i, obs, batch.state, taken, own.action)).min(-1));
        loss = rl::masked_mean(alpha(i) * own.log_prob - q, b.active);
        log_prob = own.log_prob;
      } else {
        auto y = n.actor->actor_output(n.actor->actor_input(obs[i]));
        auto own = discrete(i) ? rl::gumbel_softmax_hard(y, 1.0) : y;
        auto in = critic_input(i, obs, batch.state, taken, own);
        auto q = n.variant == MaddpgVariant::kMad4pg ? rl::distribution_mean(n.critic->outputs(in).select(2, 0), n.support)
                                                     : n.critic->forward(in).select(-1, 0);
        loss = -rl::masked_mean(q, b.active);
        if (discrete(i) && n.p.logit_reg > 0) loss = loss + n.p.logit_reg * (y * y).mean();
      }
      n.actor_optimizer->zero_grad();
      loss.backward();
      n.last_actor_grad_norm = rl::clip_grad_norm(n.actor->parameters(), n.p.max_grad_norm);
      n.actor_optimizer->step();
      n.last_actor_loss = loss.item<double>();
      // 5. MASAC's temperature, towards the target entropy.
      if (n.variant == MaddpgVariant::kMasac) {
        auto alpha_loss = rl::temperature_loss(n.log_alpha, log_prob, b.active, n.entropy_target);
        n.alpha_optimizer->zero_grad();
        alpha_loss.backward();
        n.alpha_optimizer->step();
        stats["alpha/" + group_name(i)] = alpha(i);
      }
    }
    for (size_t i : own_) {
      // A delayed actor reports its latest update's figures.
      stats["actor_loss/" + group_name(i)] = nets_[i].last_actor_loss;
      stats["actor_grad_norm/" + group_name(i)] = nets_[i].last_actor_grad_norm;
    }
    // 6. Target networks.
    for (size_t i : own_) {
      Networks& n = nets_[i];
      const bool polyak = n.p.target_update <= 1.0;
      const bool actor_step = updates % n.p.policy_delay == 0;
      if ((polyak && actor_step) || (!polyak && updates % static_cast<int64_t>(n.p.target_update) == 0)) {
        const double tau = polyak ? n.p.target_update : 1.0;
        rl::soft_update(*n.actor_target, *n.actor, tau);
        rl::soft_update(*n.critic_target, *n.critic, tau);
      }
    }
    return stats;
  }

  void save(torch::serialize::OutputArchive& archive) override {
    for (size_t i : own_) {
      Networks& n = nets_[i];
      const std::string g = "/" + group_name(i);
      auto write = [&](const std::string& key, auto& saveable) {
        torch::serialize::OutputArchive a;
        saveable.save(a);
        archive.write(key + g, a);
      };
      write("model", *n.actor);  // the acting network, where evaluation and policy loading read it
      write("actor_target", *n.actor_target);
      write("critic", *n.critic);
      write("critic_target", *n.critic_target);
      write("actor_optimizer", *n.actor_optimizer);
      write("critic_optimizer", *n.critic_optimizer);
      if (n.alpha_optimizer) {
        write("alpha_optimizer", *n.alpha_optimizer);
        archive.write("log_alpha" + g, n.log_alpha);
      }
      archive.write("last_actor_stats" + g, torch::tensor({n.last_actor_loss, n.last_actor_grad_norm}, torch::kFloat64));
    }
    archive.write("updates", updates_);
  }

  void load(torch::serialize::InputArchive& archive) override {
    for (size_t i : own_) {
      Networks& n = nets_[i];
      const std::string g = "/" + group_name(i);
      auto read = [&](const std::string& key, auto& loadable) {
        torch::serialize::InputArchive a;
        archive.read(key + g, a);
        loadable.load(a);
      };
      read("model", *n.actor);
      read("actor_target", *n.actor_target);
      read("critic", *n.critic);
      read("critic_target", *n.critic_target);
      read("actor_optimizer", *n.actor_optimizer);
      read("critic_optimizer", *n.critic_optimizer);
      if (n.alpha_optimizer) {
        torch::Tensor log_alpha;
        archive.read("log_alpha" + g, log_alpha);
        torch::NoGradGuard no_grad;
        n.log_alpha.copy_(log_alpha);
        read("alpha_optimizer", *n.alpha_optimizer);
      }
      torch::Tensor last;
      archive.read("last_actor_stats" + g, last);
      n.last_actor_loss = last[0].item<double>();
      n.last_actor_grad_norm = last[1].item<double>();
    }
    torch::Tensor updates;
    archive.read("updates", updates);
    updates_ = updates.to(torch::kInt64).reshape({1}).clone();
  }

 private:
  struct Networks {
    nn::GroupActorCritic actor{nullptr}, actor_target{nullptr};
    nn::QCritic critic{nullptr}, critic_target{nullptr};
    std::unique_ptr<torch::optim::Adam> actor_optimizer, critic_optimizer;
    MaddpgVariant variant = MaddpgVariant::kMaddpg;
    MaddpgParams p;  // the group's own [algo_params]
    rl::BoxBounds box;        // Box groups only
    double last_actor_loss = 0, last_actor_grad_norm = 0;
    torch::Tensor support;    // MAD4PG: the critic's atoms
    torch::Tensor log_alpha;  // MASAC
    std::unique_ptr<torch::optim::Adam> alpha_optimizer;
    double entropy_target = 0;
    size_t foreign_model = 0;  // a group another learner trains (no actor): its model index there
  };

  double alpha(size_t i) const { return nets_[i].log_alpha.exp().item<double>(); }

  // A MASAC group's policy draw at obs [N, A, obs]: the squashed Gaussian on a Box, the
  // straight-through Gumbel-softmax one-hot on Discrete actions; with its log-probability.
  rl::PolicySample policy_sample(size_t i, const torch::Tensor& obs) {
    auto& actor = nets_[i].actor;
    auto in = actor->actor_input(obs);
    if (discrete(i)) return rl::gumbel_softmax_sample(actor->actor_output(in));
    return rl::tanh_gaussian_sample(actor->actor_unsquashed_output(in), actor->log_std(), nets_[i].box);
  }

  static int64_t action_width(const AgentGroup& group) {
    return group.action_space.is_discrete() ? group.action_space.n() : group.action_size();
  }
  const std::string& group_name(size_t i) const { return setup_.spec.groups[setup_.learning_groups[i]].name; }
  bool discrete(size_t i) const { return setup_.spec.groups[setup_.learning_groups[i]].action_space.is_discrete(); }

  // Stored actions as critic inputs, [N, A, width]: one-hot (Discrete) or as sent (Box).
  torch::Tensor encode(size_t i, const torch::Tensor& actions) const {
    if (!discrete(i)) return actions;
    const int64_t n = setup_.spec.groups[setup_.learning_groups[i]].action_space.n();
    return torch::one_hot(actions, n).to(torch::kFloat32);
  }

  // Group i's critic inputs [N, A_i, in] (the layout in this file's header). actions: every
  // group's, [N, A_h, width_h]; own, when given: group i's actors' actions [N, A_i, width_i],
  // each agent's row with its own action replaced by it (and the others' kept).
  torch::Tensor critic_input(size_t i, const std::vector<torch::Tensor>& obs, const torch::Tensor& state,
                             const std::vector<torch::Tensor>& actions, const torch::Tensor& own = {}) const {
    const int64_t n = obs[i].size(0), a = obs[i].size(1);
    std::vector<torch::Tensor> parts;
    if (nets_[i].variant == MaddpgVariant::kDdpg) {
      parts = {obs[i], own.defined() ? own : actions[i]};
    } else {
      torch::Tensor context;
      if (nets_[i].p.critic_input == "state") {
        context = state;
      } else {
        std::vector<torch::Tensor> all;
        for (const auto& o : obs) all.push_back(o.reshape({n, -1}));
        context = torch::cat(all, -1);
      }
      parts.push_back(context.unsqueeze(1).expand({n, a, context.size(1)}));
      for (size_t h = 0; h < actions.size(); ++h) {
        if (h == i && own.defined()) {
          auto eye = torch::eye(a, own.options()).view({1, a, a, 1});
          parts.push_back((actions[i].unsqueeze(1) * (1.0 - eye) + own.unsqueeze(1) * eye).reshape({n, a, -1}));
        } else {
          parts.push_back(actions[h].reshape({n, 1, -1}).expand({n, a, actions[h].size(1) * actions[h].size(2)}));
        }
      }
    }
    if (agent_id_) parts.push_back(torch::eye(a, obs[i].options()).unsqueeze(0).expand({n, a, a}));
    return torch::cat(parts, -1);
  }

  LearnerSetup setup_;
  MaddpgParams p_;  // the run's [algo_params]: the replay's keys are read from it
  bool agent_id_;
  OffPolicyLearner* others_;  // the learner of the team's value-based groups, if it has any
  ReplaySchedule schedule_;
  std::vector<Networks> nets_;  // per learning group, those another learner trains without networks
  std::vector<size_t> own_;     // the learning groups (indices into nets_) this learner trains
  torch::Tensor updates_;  // gradient updates made: the policy delay and hard target copies count them
};

}  // namespace

bool is_maddpg_family(const std::string& name) {
  return name == "maddpg" || name == "ddpg" || name == "matd3" || name == "masac" || name == "mad4pg";
}

std::unique_ptr<OffPolicyLearner> make_maddpg_family(const LearnerSetup& setup, MaddpgVariant variant,
                                                     OffPolicyLearner* others) {
  const AgentNetworkParams model = agent_network_table().resolve(setup.model);
  if (model.recurrent) {
    throw InputError("model.recurrent = true: the MADDPG family's actors and critics are feed-forward in covey "
                     "(the recurrent agent is the value-based learners')");
  }
  return std::make_unique<MaddpgFamily>(setup, variant, maddpg_table(variant).resolve(setup.params), model, others);
}

}  // namespace covey::algos
