// Value-based learning for agent teams on replay: IQL (independent Q-learning, Tan 1993, here with
// DQN's replay and target network, Mnih et al. 2015), VDN (Sunehag et al. 2018: Q_tot = sum of
// the agents' Q) and QMIX (Rashid et al. 2018: a monotonic mixer conditioned on the state).
// Defaults follow EPyMARL (uoe-agents/epymarl, src/config/default.yaml and algs/qmix.yaml,
// vdn.yaml, iql.yaml); where covey departs (transitions instead of whole episodes), the ParamDef
// says so.
//
// Acting (explore): each learning group's agent network gives Q [B, A, n]; epsilon-greedy over
// the legal actions, epsilon from epsilon_start to epsilon_finish over epsilon_anneal_steps
// env-steps (or training episodes, epsilon_unit), linearly or geometrically (epsilon_schedule). Evaluation and deployment act greedily (argmax Q). A recurrent
// agent network ([model] recurrent, EPyMARL's RNN agent) carries its hidden state from step to
// step, zeroed where an episode starts.
//
// With a recurrent network the batch is whole episodes instead (EPyMARL's episode buffer,
// rl::TransitionReplay::sample_episodes): batch_size / episode_limit of them, each unrolled from
// a zero hidden state over its observations and final observation, 1-step targets at every step,
// the loss the mean over the episodes' valid steps. Otherwise:
//
// One update, top to bottom:
//  1. batch_size transitions drawn uniformly from the replay, with n-step returns and discounts
//     (0 after a termination; a truncated episode bootstraps from its final observation, or with
//     time_limit_bootstrap = false counts as terminated, as EPyMARL's runner stores it).
//  2. Q of the stored actions under the online networks; next-state values from the target
//     networks at the online networks' argmax over legal actions (double_q), or their max.
//  3. With standardise_rewards, rewards are standardised inside the n-step sums by the running
//     moments of every reward stored: per group for IQL, of the team reward for the mixers.
//  4. Targets and loss: IQL, per agent, y = G + d * Q'(next), loss = mean over active agents of
//     (Q - y)^2; VDN and QMIX, per transition, y = G_team + d_team * Mix'(Q'(next), s'),
//     loss = mean of (Mix(Q, s) - y)^2 (a masked agent's Q counts as 0 in the mix). With
//     bellman_rate a < 1 the target moves only part of the way from the target network's own
//     value of the stored action: y = (1 - a) Q'(s, u) + a y (Mix' of Q'(s, u) for the mixers).
//  5. One Adam step on every agent network and the mixer, the global gradient norm clipped to
//     max_grad_norm.
//  6. Target networks: a hard copy every target_update updates, or with target_update <= 1 a
//     Polyak average with tau = target_update after every update (EPyMARL's
//     target_update_interval_or_tau).
#include "covey/algos/value_based.h"

#include <cmath>
#include <stdexcept>

#include "covey/core/error.h"
#include "covey/nn/mixers.h"
#include "covey/policy/acting.h"
#include "covey/rl/losses.h"
#include "covey/rl/q_learning.h"

namespace covey::algos {

const ParamTable<ValueBasedParams>& value_based_table(Mixer mixer) {
  auto make = [](bool qmix) {
    using P = ValueBasedParams;
    ParamTable<P> t;
    t.real("lr", &P::lr, 5e-4, 1e-7, 1.0, "Adam learning rate (EPyMARL lr 0.0005)")
        .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (EPyMARL gamma 0.99)")
        .real("max_grad_norm", &P::max_grad_norm, 10.0, 0.0, 1e9,
              "global gradient norm clip, 0 = off (EPyMARL grad_norm_clip 10)")
        .integer("buffer_size", &P::buffer_size, 125000, 1, 100000000,
                 "replay capacity in transitions (EPyMARL buffer_size 5000 episodes: 125000 transitions "
                 "of MPE's 25-step episodes)")
        .integer("batch_size", &P::batch_size, 800, 1, 1000000,
                 "transitions per update (EPyMARL batch_size 32 episodes: 800 transitions on MPE)")
        .integer("learning_starts", &P::learning_starts, 800, 1, 100000000,
                 "transitions stored before the first update (EPyMARL waits for batch_size episodes)")
        .integer("n_step", &P::n_step, 1, 1, 1000, "n-step returns (EPyMARL's QMIX: 1-step targets)")
        .real("updates_per_step", &P::updates_per_step, 1.0, 1e-6, 1000.0,
              "gradient updates per vector step of all envs (EPyMARL: one per collected episode, "
              "i.e. num_envs / 25 on MPE)")
        .real("target_update", &P::target_update, 200.0, 1e-6, 1e9,
              "above 1: hard target copy every this many updates; at most 1: Polyak tau per update "
              "(EPyMARL target_update_interval_or_tau 200)")
        .real("epsilon_start", &P::epsilon_start, 1.0, 0.0, 1.0, "initial exploration (EPyMARL epsilon_start 1.0)")
        .real("epsilon_finish", &P::epsilon_finish, 0.05, 0.0, 1.0, "final exploration (EPyMARL epsilon_finish 0.05)")
        .integer("epsilon_anneal_steps", &P::epsilon_anneal_steps, 50000, 0, 1000000000,
                 "length of the decay, in epsilon_unit (EPyMARL epsilon_anneal_time 50000 env-steps)")
        .choice("epsilon_unit", &P::epsilon_unit, "env_steps", {"env_steps", "episodes"},
                "what epsilon_anneal_steps counts: env-steps, or training episodes finished over all envs "
                "(the rescue study decays epsilon per episode)")
        .choice("epsilon_schedule", &P::epsilon_schedule, "linear", {"linear", "exponential"},
                "linear from epsilon_start to epsilon_finish (EPyMARL); exponential: times "
                "(finish / start)^(1 / epsilon_anneal_steps) per unit, reaching epsilon_finish at the same "
                "horizon (a decay by 1% per episode from 1 to 0.01 is 458 episodes)")
        .real("bellman_rate", &P::bellman_rate, 1.0, 1e-6, 1.0,
              "the target moves this part of the way from the target network's value of the stored action, "
              "y = (1 - rate) Q'(s, u) + rate (G + d Q'(next)); 1: plain DQN (the rescue study's 'learning "
              "rate 0.9 for the Bellman equation'; with the online network in Q'(s, u)'s place it would only "
              "rescale the gradient, which Adam undoes)")
        .boolean("double_q", &P::double_q, true, "double Q-learning targets (EPyMARL double_q True)")
        .boolean("standardise_rewards", &P::standardise_rewards, true,
                 "standardise rewards by the running moments of the stored ones (EPyMARL standardise_rewards True, "
                 "whose moments count sampled rewards)")
        .boolean("time_limit_bootstrap", &P::time_limit_bootstrap, true,
                 "a target at a time limit bootstraps from the final observation; false values it as a "
                 "termination, as EPyMARL's runner stores a time limit (its MPE targets are then "
                 "finite-horizon returns)")
        .boolean("checkpoint_replay", &P::checkpoint_replay, true,
                 "checkpoints hold the replay buffer (exact resume); false keeps them small");
    if (qmix) {
      t.integer("mixing_embed", &P::mixing_embed, 32, 1, 4096, "QMIX mixer width (EPyMARL mixing_embed_dim 32)")
          .integer("hypernet_embed", &P::hypernet_embed, 64, 1, 4096, "hypernetwork width (EPyMARL hypernet_embed 64)")
          .integer("hypernet_layers", &P::hypernet_layers, 2, 1, 2, "hypernetwork layers (EPyMARL hypernet_layers 2)");
    }
    return t;
  };
  static const ParamTable<ValueBasedParams> plain = make(false), qmix = make(true);
  return mixer == Mixer::kQmix ? qmix : plain;
}

const ParamTable<AgentNetworkParams>& agent_network_table() {
  using M = AgentNetworkParams;
  static const auto table = [] {
    ParamTable<M> t;
    t.integer("hidden", &M::hidden, 64, 1, 65536, "units per hidden layer (EPyMARL hidden_dim 64)")
        .integer("layers", &M::layers, 2, 0, 64, "hidden layers (EPyMARL's feed-forward agent: 2)")
        .choice("activation", &M::activation, "relu", {"relu", "tanh"}, "hidden activation (EPyMARL: ReLU)")
        .boolean("layer_norm", &M::layer_norm, false, "LayerNorm on the network inputs (EPyMARL: none)")
        .boolean("share_parameters", &M::share_parameters, true,
                 "one network for every agent of a group (EPyMARL agent parameter sharing)")
        .boolean("agent_id", &M::agent_id, true, "append the agent's one-hot id (EPyMARL obs_agent_id True)")
        .boolean("recurrent", &M::recurrent, false,
                 "iql, vdn, qmix: MLP -> GRU -> head agent network trained on whole episodes (EPyMARL's "
                 "rnn agent, its default; covey's default is the feed-forward agent, MPE being fully observed)");
    add_encoder_rows(t);
    return t;
  }();
  return table;
}

namespace {

class ValueBased final : public OffPolicyLearner {
 public:
  ValueBased(const LearnerSetup& setup, Mixer mixer, const ValueBasedParams& p, const AgentNetworkParams& m)
      : setup_(setup), mixer_(mixer), p_(p) {
    schedule_ = {p.buffer_size, p.batch_size, p.learning_starts, p.updates_per_step, p.checkpoint_replay};
    std::vector<torch::Tensor> params;
    int64_t agents = 0;
    for (int g : setup.learning_groups) {
      const AgentGroup& group = setup.spec.groups[g];
      if (!group.action_space.is_discrete()) {
        throw InputError("algorithm " + name() + " needs Discrete actions, but group " + group.name + " of " +
                         setup.spec.name + " has Box actions (MPE: continuous_actions = false)");
      }
      nn::ActorCriticOptions o;
      set_network_body(m, o);
      o = for_group(o, setup.spec, group);
      o.value_norm = false;
      o.critic = false;
      o.recurrent = m.recurrent;
      if (m.recurrent) {
        explore_h_.push_back(torch::zeros({setup.num_envs, group.num_agents(), m.hidden},
                                          torch::TensorOptions().device(setup.device)));
      }
      online_.push_back(nn::GroupActorCritic(o));
      target_.push_back(nn::GroupActorCritic(o));
      online_.back()->to(setup.device);
      target_.back()->to(setup.device);
      rl::soft_update(*target_.back(), *online_.back(), 1.0);
      for (auto& t : online_.back()->parameters()) params.push_back(t);
      agents += group.num_agents();
    }
    if (mixer_ == Mixer::kQmix) {
      if (setup.spec.state_size() == 0) throw InputError("qmix needs a global state, and " + setup.spec.name + " has none");
      nn::QMixerOptions q{agents, setup.spec.state_size(), p.mixing_embed, p.hypernet_embed, p.hypernet_layers};
      mixer_online_ = nn::QMixer(q);
      mixer_target_ = nn::QMixer(q);
      mixer_online_->to(setup.device);
      mixer_target_->to(setup.device);
      rl::soft_update(*mixer_target_, *mixer_online_, 1.0);
      for (auto& t : mixer_online_->parameters()) params.push_back(t);
    }
    if (m.recurrent) {
      explore_episode_.assign(static_cast<size_t>(setup.num_envs), 1);  // every env runs its first episode
      if (setup.spec.episode_limit <= 0) {
        throw InputError("model.recurrent = true: " + name() + " trains a recurrent network on whole episodes, and " +
                         setup.spec.name + " sets no episode limit");
      }
      if (p.n_step != 1) {
        throw InputError("model.recurrent = true: " + name() + " trains on whole episodes with 1-step targets, so "
                         "algo_params.n_step must be 1 (it is " + std::to_string(p.n_step) + ")");
      }
      if (p.bellman_rate != 1.0) {
        throw InputError("model.recurrent = true: algo_params.bellman_rate = " + std::to_string(p.bellman_rate) +
                         " needs the feed-forward agent network (model.recurrent = false)");
      }
    }
    params_ = params;
    optimizer_ = std::make_unique<torch::optim::Adam>(params, torch::optim::AdamOptions(p.lr));
    updates_ = torch::zeros({1}, torch::kInt64);
  }

  const ReplaySchedule& schedule() const override { return schedule_; }
  std::vector<std::string> stat_names() const override { return {"td_loss", "q_taken", "target", "grad_norm", "epsilon"}; }
  size_t num_models() const override { return online_.size(); }
  nn::GroupActorCritic& model(size_t i) override { return online_[i]; }

  // The greedy action of the target network, the policy its targets assume. A recurrent network
  // would need the hidden state of each sampled step, which a transition batch does not carry;
  // a mixed team with the MADDPG family, which refuses recurrent models, never asks for it.
  torch::Tensor target_actions(size_t i, const torch::Tensor& obs, const torch::Tensor& mask) override {
    if (target_[i]->recurrent()) throw std::logic_error(name() + ": target_actions() of a recurrent network");
    torch::NoGradGuard no_grad;
    return rl::masked_argmax(target_[i]->actor_output(target_[i]->actor_input(obs)), mask);
  }

  std::vector<torch::Tensor> explore(VectorEnv& env, int64_t env_steps) override {
    int64_t t = env_steps;
    if (p_.epsilon_unit == "episodes") {  // finished over every env: each has started one more
      t = 0;
      for (int64_t k = 0; k < env.num_envs(); ++k) t += env.episodes_started(k) - 1;
    }
    epsilon_ = p_.epsilon_schedule == "exponential"
                   ? rl::exponential_schedule(p_.epsilon_start, p_.epsilon_finish, p_.epsilon_anneal_steps, t)
                   : rl::linear_schedule(p_.epsilon_start, p_.epsilon_finish, p_.epsilon_anneal_steps, t);
    // A recurrent network's state is zeroed in envs that started an episode since the last step,
    // told by their episode counters (which a checkpoint restores, unlike the last step's flags).
    torch::Tensor new_episode;
    if (!explore_h_.empty()) {
      std::vector<float> keep(static_cast<size_t>(env.num_envs()));
      for (int64_t k = 0; k < env.num_envs(); ++k) {
        const int64_t started = env.episodes_started(k);
        keep[k] = started == explore_episode_[k] ? 1.0f : 0.0f;
        explore_episode_[k] = started;
      }
      new_episode = torch::tensor(keep).to(setup_.device).view({-1, 1, 1});
    }
    std::vector<torch::Tensor> out;
    for (size_t i = 0; i < online_.size(); ++i) {
      const int g = setup_.learning_groups[i];
      torch::InferenceMode inference;
      auto in = online_[i]->actor_input(policy::obs_tensor(env, g, setup_.device));
      torch::Tensor q;
      if (online_[i]->recurrent()) {
        torch::Tensor next;
        q = online_[i]->actor_output(in, explore_h_[i] * new_episode, &next);
        explore_h_[i] = next;
      } else {
        q = online_[i]->actor_output(in);
      }
      auto actions = rl::epsilon_greedy(q, policy::action_mask_tensor(env, g, setup_.device), epsilon_);
      policy::write_actions(env, g, actions);
      out.push_back(actions);
    }
    return out;
  }

  std::map<std::string, double> update(const rl::TransitionReplay& replay) override {
    // 1-4. The batch, its targets and the loss.
    const Loss l = online_[0]->recurrent() ? episode_loss(replay) : transition_loss(replay);
    // 5. The gradient step.
    optimizer_->zero_grad();
    l.loss.backward();
    const double grad_norm = rl::clip_grad_norm(params_, p_.max_grad_norm);
    optimizer_->step();
    // 6. Target networks.
    const int64_t updates = updates_.item<int64_t>() + 1;
    updates_.fill_(updates);
    const bool polyak = p_.target_update <= 1.0;
    if (polyak || updates % static_cast<int64_t>(p_.target_update) == 0) {
      const double tau = polyak ? p_.target_update : 1.0;
      for (size_t i = 0; i < online_.size(); ++i) rl::soft_update(*target_[i], *online_[i], tau);
      if (mixer_online_) rl::soft_update(*mixer_target_, *mixer_online_, tau);
    }
    return {{"td_loss", l.loss.item<double>()},
            {"q_taken", l.q_mean},
            {"target", l.target_mean},
            {"grad_norm", grad_norm},
            {"epsilon", epsilon_}};
  }

 private:
  struct Loss {
    torch::Tensor loss;
    double q_mean = 0, target_mean = 0;
  };

  Loss transition_loss(const rl::TransitionReplay& replay) {
    // 1. The batch.
    const rl::ReplayBatch batch = sample_batch(replay, p_);
    // 2. Q of the stored actions; next-state values.
    std::vector<torch::Tensor> taken, next_values;
    for (size_t i = 0; i < online_.size(); ++i) {
      const auto& b = batch.groups[i];
      auto q = online_[i]->actor_output(online_[i]->actor_input(b.obs));  // [N, A, n]
      taken.push_back(q.gather(-1, b.actions.unsqueeze(-1)).squeeze(-1));
      torch::NoGradGuard no_grad;
      auto target_q = target_[i]->actor_output(target_[i]->actor_input(b.next_obs));
      auto online_next = p_.double_q ? online_[i]->actor_output(online_[i]->actor_input(b.next_obs)) : torch::Tensor();
      next_values.push_back(rl::next_state_values(target_q, online_next, b.next_mask, p_.double_q));
    }
    // 3-4. Targets and the loss.
    torch::Tensor loss;
    double q_mean = 0, target_mean = 0;
    if (mixer_ == Mixer::kNone) {
      loss = torch::zeros({}, taken[0].options());
      for (size_t i = 0; i < online_.size(); ++i) {
        const auto& b = batch.groups[i];
        torch::Tensor y;
        {
          torch::NoGradGuard no_grad;
          y = rl::td_targets(standardised(b.returns, b.weights, replay.reward_moments(i)), b.discounts, next_values[i]);
          if (p_.bellman_rate < 1.0) y = rl::partial_targets(target_taken(i, b), y, p_.bellman_rate);
        }
        auto error = taken[i] - y;
        loss = loss + rl::masked_mean(error * error, b.active);
        q_mean += rl::masked_mean(taken[i].detach(), b.active).item<double>() / online_.size();
        target_mean += rl::masked_mean(y, b.active).item<double>() / online_.size();
      }
    } else {
      std::vector<torch::Tensor> q_all, next_all;
      for (size_t i = 0; i < online_.size(); ++i) {
        q_all.push_back(taken[i] * batch.groups[i].active);
        next_all.push_back(next_values[i] * batch.groups[i].active);
      }
      auto q = torch::cat(q_all, 1), next = torch::cat(next_all, 1);
      auto q_tot = mix(mixer_online_, q, batch.state);
      torch::Tensor y;
      {
        torch::NoGradGuard no_grad;
        y = rl::td_targets(standardised(batch.team_returns, batch.team_weights, replay.team_reward_moments()),
                           batch.team_discounts, mix(mixer_target_, next, batch.next_state));
        if (p_.bellman_rate < 1.0) {
          std::vector<torch::Tensor> old_all;
          for (size_t i = 0; i < online_.size(); ++i) {
            old_all.push_back(target_taken(i, batch.groups[i]) * batch.groups[i].active);
          }
          y = rl::partial_targets(mix(mixer_target_, torch::cat(old_all, 1), batch.state), y, p_.bellman_rate);
        }
      }
      auto error = q_tot - y;
      loss = (error * error).mean();
      q_mean = q_tot.mean().item<double>();
      target_mean = y.mean().item<double>();
    }
    return {loss, q_mean, target_mean};
  }

  // The target network's Q of the stored actions [N, A] (no gradient): where bellman_rate < 1
  // starts the target from.
  torch::Tensor target_taken(size_t i, const rl::GroupTransitions& b) {
    torch::NoGradGuard no_grad;
    auto q = target_[i]->actor_output(target_[i]->actor_input(b.obs));
    return q.gather(-1, b.actions.unsqueeze(-1)).squeeze(-1);
  }

  // The recurrent networks' loss on whole episodes [L, N, ...] (valid marks the episodes' steps).
  Loss episode_loss(const rl::TransitionReplay& replay) {
    const int64_t length = setup_.spec.episode_limit;
    const rl::EpisodeBatch batch = replay.sample_episodes(std::max<int64_t>(1, p_.batch_size / length), length);
    const int64_t episodes = batch.valid.size(1);
    // A time limit counts as a termination unless time_limit_bootstrap.
    auto discount = p_.gamma * (p_.time_limit_bootstrap ? torch::ones_like(batch.ended) : 1.0 - batch.ended);
    std::vector<torch::Tensor> taken, next_values, masks;
    for (size_t i = 0; i < online_.size(); ++i) {
      const auto& b = batch.groups[i];
      // x[k] is what the agents saw at step k, x[L] the observation after the last step; within
      // an episode next_obs[k] = obs[k + 1], at its end next_obs holds the final observation.
      auto x = torch::cat({b.obs.slice(0, 0, 1), b.next_obs}, 0);
      const auto shape = x.sizes();
      auto in = [&](nn::GroupActorCritic& net) {
        auto flat = net->actor_input(x.reshape({shape[0] * shape[1], shape[2], shape[3]}));
        return flat.reshape({shape[0], shape[1], shape[2], flat.size(-1)});
      };
      auto h0 = torch::zeros({episodes, shape[2], online_[i]->hidden_size()}, x.options());
      auto one_episode = torch::ones({shape[0], shape[1], shape[2]}, x.options());
      auto q = online_[i]->unroll_actor_output(in(online_[i]), h0, one_episode);  // [L + 1, N, A, n]
      taken.push_back(q.slice(0, 0, length).gather(-1, b.actions.unsqueeze(-1)).squeeze(-1));
      masks.push_back(b.active * batch.valid.unsqueeze(-1));
      torch::NoGradGuard no_grad;
      auto target_q = target_[i]->unroll_actor_output(in(target_[i]), h0, one_episode).slice(0, 1);
      auto online_next = p_.double_q ? q.slice(0, 1).detach() : torch::Tensor();
      next_values.push_back(rl::next_state_values(target_q, online_next, b.next_mask, p_.double_q));
    }
    auto ones = torch::ones_like(batch.valid);
    Loss out;
    if (mixer_ == Mixer::kNone) {
      out.loss = torch::zeros({}, taken[0].options());
      for (size_t i = 0; i < online_.size(); ++i) {
        const auto& b = batch.groups[i];
        torch::Tensor y;
        {
          torch::NoGradGuard no_grad;
          y = rl::td_targets(standardised(b.rewards, ones.unsqueeze(-1), replay.reward_moments(i)),
                             discount.unsqueeze(-1) * b.bootstrap, next_values[i]);
        }
        auto error = taken[i] - y;
        out.loss = out.loss + rl::masked_mean(error * error, masks[i]);
        out.q_mean += rl::masked_mean(taken[i].detach(), masks[i]).item<double>() / online_.size();
        out.target_mean += rl::masked_mean(y, masks[i]).item<double>() / online_.size();
      }
      return out;
    }
    std::vector<torch::Tensor> q_all, next_all;
    for (size_t i = 0; i < online_.size(); ++i) {
      q_all.push_back(taken[i] * batch.groups[i].active);
      next_all.push_back(next_values[i] * batch.groups[i].active);
    }
    const int64_t rows = length * episodes;
    auto flat = [&](const torch::Tensor& t) { return t.reshape({rows, t.size(-1)}); };
    auto q_tot = mix(mixer_online_, flat(torch::cat(q_all, -1)), flat(batch.state)).reshape({length, episodes});
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      auto next_tot = mix(mixer_target_, flat(torch::cat(next_all, -1)), flat(batch.next_state)).reshape({length, episodes});
      y = rl::td_targets(standardised(batch.team_reward, ones, replay.team_reward_moments()),
                         discount * batch.team_bootstrap, next_tot);
    }
    auto error = q_tot - y;
    out.loss = rl::masked_mean(error * error, batch.valid);
    out.q_mean = rl::masked_mean(q_tot.detach(), batch.valid).item<double>();
    out.target_mean = rl::masked_mean(y, batch.valid).item<double>();
    return out;
  }


 public:
  void save(torch::serialize::OutputArchive& archive) override {
    for (size_t i = 0; i < online_.size(); ++i) {
      const std::string name = setup_.spec.groups[setup_.learning_groups[i]].name;
      torch::serialize::OutputArchive online, target;
      online_[i]->save(online);
      target_[i]->save(target);
      archive.write("model/" + name, online);
      archive.write("target/" + name, target);
    }
    if (mixer_online_) {
      torch::serialize::OutputArchive online, target;
      mixer_online_->save(online);
      mixer_target_->save(target);
      archive.write("mixer", online);
      archive.write("target_mixer", target);
    }
    torch::serialize::OutputArchive optimizer;
    optimizer_->save(optimizer);
    archive.write("optimizer", optimizer);
    archive.write("updates", updates_);
    // A recurrent agent's state while exploring: an exact resume continues from it.
    for (size_t i = 0; i < explore_h_.size(); ++i) archive.write("explore_hidden/" + std::to_string(i), explore_h_[i]);
    if (!explore_h_.empty()) archive.write("explore_episodes", torch::tensor(explore_episode_, torch::kInt64));
  }

  void load(torch::serialize::InputArchive& archive) override {
    for (size_t i = 0; i < online_.size(); ++i) {
      const std::string name = setup_.spec.groups[setup_.learning_groups[i]].name;
      torch::serialize::InputArchive online, target;
      archive.read("model/" + name, online);
      archive.read("target/" + name, target);
      online_[i]->load(online);
      target_[i]->load(target);
    }
    if (mixer_online_) {
      torch::serialize::InputArchive online, target;
      archive.read("mixer", online);
      archive.read("target_mixer", target);
      mixer_online_->load(online);
      mixer_target_->load(target);
    }
    torch::serialize::InputArchive optimizer;
    archive.read("optimizer", optimizer);
    optimizer_->load(optimizer);
    torch::Tensor updates;
    archive.read("updates", updates);
    updates_ = updates.to(torch::kInt64).reshape({1}).clone();
    for (size_t i = 0; i < explore_h_.size(); ++i) {
      torch::Tensor h;
      archive.read("explore_hidden/" + std::to_string(i), h);
      if (h.sizes() != explore_h_[i].sizes()) throw InputError("the checkpoint's exploring hidden state has another shape than this run's");
      explore_h_[i] = h.to(setup_.device);
    }
    if (!explore_h_.empty()) {
      torch::Tensor episodes;
      archive.read("explore_episodes", episodes);
      if (episodes.numel() != static_cast<int64_t>(explore_episode_.size())) {
        throw InputError("the checkpoint's exploring episode counters are for another number of envs");
      }
      auto e = episodes.to(torch::kInt64).contiguous();
      explore_episode_.assign(e.data_ptr<int64_t>(), e.data_ptr<int64_t>() + e.numel());
    }
  }

 private:
  std::string name() const { return mixer_ == Mixer::kNone ? "iql" : mixer_ == Mixer::kVdn ? "vdn" : "qmix"; }

  // sum_k gamma^k (r_k - mu) / sigma from the n-step sums (covey/rl/replay.h).
  torch::Tensor standardised(const torch::Tensor& returns, const torch::Tensor& weights,
                             const rl::TransitionReplay::Moments& m) const {
    if (!p_.standardise_rewards) return returns;
    return (returns - m.mean * weights) / m.stddev();
  }

  torch::Tensor mix(nn::QMixer& mixer, const torch::Tensor& q, const torch::Tensor& state) {
    return mixer_ == Mixer::kQmix ? mixer->forward(q, state) : nn::vdn_mix(q);
  }

  LearnerSetup setup_;
  Mixer mixer_;
  ValueBasedParams p_;
  ReplaySchedule schedule_;
  std::vector<nn::GroupActorCritic> online_, target_;
  nn::QMixer mixer_online_{nullptr}, mixer_target_{nullptr};
  std::vector<torch::Tensor> params_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  torch::Tensor updates_;  // gradient updates made, for the hard target copies
  std::vector<torch::Tensor> explore_h_;  // recurrent networks: per group [B, A, hidden] while exploring
  std::vector<int64_t> explore_episode_;  // per env, the episodes it had started when explore_h_ was last used
  double epsilon_ = 1.0;   // the exploration of the latest step
};

}  // namespace

Mixer parse_mixer(const std::string& name) {
  if (name == "iql") return Mixer::kNone;
  if (name == "vdn") return Mixer::kVdn;
  if (name == "qmix") return Mixer::kQmix;
  throw InputError("'" + name + "' is not a value-based algorithm (iql, vdn, qmix)");
}

std::unique_ptr<OffPolicyLearner> make_value_based(const LearnerSetup& setup, Mixer mixer) {
  return std::make_unique<ValueBased>(setup, mixer, value_based_table(mixer).resolve(setup.params),
                                      agent_network_table().resolve(setup.model));
}

}  // namespace covey::algos
