// The networked family's learner: NetworkedTraining collects rollouts with a NetworkedTeam
// (team.h) and updates its networks, as the algorithms of deeprl_network (Chu et al., ICLR 2020)
// do. Hyperparameters: networked_table() below, each with its source; networked.h has the family.
//
// One update, every rollout_steps steps of every env (the reference's batch_size 60, one env):
//  1. The LSTMs unroll the rollout again with gradients from the states acting started from,
//     replaying the channel's recorded randomness, so learned messages get their gradients
//     through it (unroll()).
//  2. (first pass) Spatially discounted rewards r~_i = sum_j alpha^d(i,j) r_j, d the hop distance
//     on the team's graph (spatial_discount_matrix), divided by reward_divisor (the reference's
//     reward_norm).
//  3. (first pass) GAE(lambda) advantages on the shared estimator (covey/rl/advantages.h):
//     lambda = 1 gives the reference's A = R - V with R_t = r~_t + gamma R_{t+1} (1 - done_t),
//     bootstrapped after the last step with V(next observation, the neighbours' sampled next
//     actions): the action then really taken. As in the reference, an episode's end stops the
//     return, the 600-step limit included; after a termination the value is zero, or
//     (terminal_value = "last_reward") the last reward repeated for ever, r / (1 - gamma).
//     Returns R = A + V. normalize_advantages: A standardised over the batch
//     (rl::standardize_advantages); value_norm: the critics regress ValueNorm-standardised R.
//  4. Loss per agent -mean(log pi(a) A) (clip > 0: PPO's clipped surrogate on the acting policy's
//     ratio, rl::clipped_surrogate) + 0.5 value_coef mean((R - V)^2) - entropy_coef mean(H), means
//     over time and envs, summed over agents.
//  5. One RMSProp step: share_parameters first makes every agent's gradient the agents' mean;
//     the gradient norm is clipped to max_grad_norm (rl::clip_stacked_grad_norm) per agent for
//     net_ia2c / net_ia2c_fp (the reference's one optimiser per agent), over the whole team for
//     the others (their joint MA2C policies). Steps 1, 4 and 5 repeat `epochs` times.
//  6. consensusnet only: every agent's LSTM weights (consensus_scope = "all": every weight) become
//     the mean of its own and its neighbours' as received over the channel, all agents at once
//     (the TensorFlow version's simultaneous assigns), consensus_rounds times.
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "covey/algos/networked/networked.h"
#include "covey/algos/networked/team_archive.h"
#include "covey/comm/channel.h"
#include "covey/comm/shared_observations.h"
#include "covey/comm/topology.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/nn/normalizers.h"
#include "covey/nn/tensor_channel.h"
#include "covey/policy/acting.h"
#include "covey/rl/advantages.h"
#include "covey/rl/losses.h"
#include "covey/rl/runner.h"

namespace covey::algos {

torch::Tensor spatial_discount_matrix(const comm::Topology& graph, double alpha) {
  const int64_t agents = graph.agents;
  const std::vector<int> hops = comm::hop_distances(graph);
  auto w = torch::empty({agents, agents});
  for (int64_t j = 0; j < agents; ++j) {
    for (int64_t i = 0; i < agents; ++i) {
      const int d = hops[static_cast<size_t>(j * agents + i)];
      // No path: nothing reaches i from j, except with alpha 1, the global reward.
      const double distance = d == comm::kUnreachable ? std::numeric_limits<double>::infinity() : d;
      w[j][i] = std::pow(alpha, distance);
    }
  }
  return w;
}

torch::Tensor consensus_average(const torch::Tensor& weights, const torch::Tensor& received,
                                const torch::Tensor& slot_mask) {
  auto mask = slot_mask.to(weights.dtype());
  std::vector<int64_t> slots_shape = {mask.size(0), mask.size(1)}, agent_shape = {mask.size(0)};
  for (int64_t d = 1; d < weights.dim(); ++d) {
    slots_shape.push_back(1);
    agent_shape.push_back(1);
  }
  auto from_neighbours = (received * mask.reshape(slots_shape)).sum(1);
  return (weights + from_neighbours) / (1.0 + mask.sum(1).reshape(agent_shape));
}

const ParamTable<NetworkedParams>& networked_table(NetVariant variant) {
  using P = NetworkedParams;
  auto make = [](NetVariant v) {
    // The reference's reward_norm: 800 for ia2c, ia2c_fp and ia2c_cu, 5000 for ma2c_nc, cnet, dial.
    const bool joint = v == NetVariant::kNeurComm || v == NetVariant::kCommNet || v == NetVariant::kDial;
    ParamTable<P> t;
    t.real("lr", &P::lr, 5e-4, 0.0, 1.0, "RMSProp learning rate, constant (deeprl_network lr_init 5e-4)")
        .real("rmsp_alpha", &P::rmsp_alpha, 0.99, 0.0, 1.0, "RMSProp decay (deeprl_network rmsp_alpha 0.99)")
        .real("rmsp_epsilon", &P::rmsp_epsilon, 1e-5, 1e-12, 1.0, "RMSProp epsilon (deeprl_network rmsp_epsilon 1e-5)")
        .real("max_grad_norm", &P::max_grad_norm, 40.0, 0.0, 1e9,
              "global gradient norm clip, 0 = off (deeprl_network max_grad_norm 40)")
        .real("gamma", &P::gamma, 0.99, 0.0, 1.0, "discount (deeprl_network gamma 0.99)")
        .real("entropy_coef", &P::entropy_coef, 0.05, 0.0, 10.0, "entropy bonus weight (deeprl_network entropy_coef 0.05)")
        .real("value_coef", &P::value_coef, 0.5, 0.0, 100.0, "value loss weight (deeprl_network value_coef 0.5)")
        .integer("rollout_steps", &P::rollout_steps, 60, 1, 100000,
                 "steps per env between updates (deeprl_network batch_size 60)")
        .real("gae_lambda", &P::gae_lambda, 1.0, 0.0, 1.0,
              "GAE lambda of the advantages; 1 = the reference's bootstrapped n-step returns (a covey "
              "departure when lower: less variance)")
        .choice("terminal_value", &P::terminal_value, "zero", {"zero", "last_reward"},
                "the value after a termination: zero (the reference), or the last reward repeated forever, "
                "r / (1 - gamma) (a covey departure: CACC's collision then costs more than driving on)")
        .integer("epochs", &P::epochs, 1, 1, 1000,
                 "passes over each rollout per update, each one optimiser step; 1 = the reference's single "
                 "A2C step (a covey departure when higher: more learning per sample)")
        .real("clip", &P::clip, 0.0, 0.0, 10.0,
              "PPO's clip of the probability ratio to the acting policy's, 1 +- clip; 0 = no ratio, the "
              "reference's A2C loss (a covey departure when positive: with epochs > 1 it keeps the passes "
              "near the policy that collected the data)")
        .boolean("same_initial_weights", &P::same_initial_weights, false,
                 "every agent starts from agent 0's initial weights (a covey departure; the reference "
                 "initialises each agent's network on its own, and averaging independent weights, as "
                 "consensus does, shrinks them)")
        .boolean("value_norm", &P::value_norm, false,
                 "the critics regress returns standardised by MAPPO's ValueNorm (running mean and variance) "
                 "and their outputs are mapped back; a covey departure: CACC's returns reach hundreds")
        .boolean("normalize_advantages", &P::normalize_advantages, false,
                 "standardise each update's advantages over its agent-steps, (A - mean) / (std + 1e-5), as "
                 "the on-policy family does (a covey departure; the reference does not)")
        .real("reward_divisor", &P::reward_divisor, joint ? 5000 : 800, 1e-9, 1e12,
              "rewards are divided by this (deeprl_network's reward_norm: 800 for ia2c/ia2c_fp/ia2c_cu, "
              "5000 for ma2c_nc/cnet/dial)")
        .real("spatial_discount", &P::spatial_discount, 1.0, 0.0, 1.0,
              "alpha of the spatially discounted reward; 1 = every agent learns the global reward "
              "(deeprl_network coop_gamma: -1, i.e. global, on catch-up; slow-down ia2c 0.8, ia2c_fp 0.9, "
              "ia2c_cu 0.8, the others -1)")
        .choice("critic_channel", &P::critic_channel, "comm", {"comm", "clean"},
                "neighbours' actions reach the critics over the env's channel, or clean");
    if (v == NetVariant::kDial) {
      t.boolean("own_action_input", &P::own_action_input, true,
                "the one-hot of the agent's own previous greedy action joins its LSTM's input "
                "(deeprl_network ma2c_dial); false leaves it out (a covey departure: the greedy "
                "action no longer feeds itself back; on slow-down the chosen policies then mixed "
                "actions where with it they kept to action 3)");
    }
    if (v == NetVariant::kConsensus) {
      t.choice("consensus_channel", &P::consensus_channel, "comm", {"comm", "clean"},
               "consensus weights cross the env's channel (its noise, delay and loss), or clean")
          .choice("consensus_scope", &P::consensus_scope, "lstm", {"lstm", "all"},
                  "the weights averaged after each update: the LSTM's (deeprl_network ia2c_cu), or "
                  "every weight, input layers and heads too (a covey departure: the agents' networks "
                  "then pool what each learns from its own vehicle)")
          .integer("consensus_rounds", &P::consensus_rounds, 1, 1, 1000,
                   "averaging rounds after each update, each one exchange over the channel (the "
                   "reference: 1; more bring every agent closer to the team's mean)");
    }
    return t;
  };
  static const std::vector<ParamTable<P>> tables = [&] {
    std::vector<ParamTable<P>> out;
    for (NetVariant v : {NetVariant::kIa2c, NetVariant::kFingerprint, NetVariant::kConsensus, NetVariant::kNeurComm,
                         NetVariant::kCommNet, NetVariant::kDial}) {
      if (static_cast<size_t>(v) != out.size()) throw std::logic_error("networked_table: NetVariant out of order");
      out.push_back(make(v));
    }
    return out;
  }();
  return tables.at(static_cast<size_t>(variant));
}

const ParamTable<NetworkedModelParams>& networked_model_table() {
  using M = NetworkedModelParams;
  static const auto table =
      ParamTable<M>()
          .integer("fc", &M::fc, 64, 1, 4096, "units of the input layers (deeprl_network num_fc 64)")
          .integer("hidden", &M::hidden, 64, 1, 4096, "LSTM units (deeprl_network num_lstm 64)")
          .boolean("share_parameters", &M::share_parameters, false,
                   "every agent uses the same weights (agent 0's initial ones; the gradient is the agents' "
                   "mean); a covey departure: each network learns from every vehicle's data");
  return table;
}

namespace {

class NetworkedTraining final : public algos::TrainingAlgorithm {
 public:
  NetworkedTraining(NetVariant variant, const algos::TrainingSetup& setup)
      : variant_(variant),
        setup_(setup.learner),
        p_(networked_table(variant).resolve(setup.learner.params)),
        m_(networked_model_table().resolve(setup.learner.model)),
        env_(*setup.factory, setup.learner.num_envs, setup.seed, setup.threads),
        tally_(env_) {
    const EnvSpec& spec = setup.learner.spec;
    if (spec.groups.size() != 1 || setup.learner.learning_groups.size() != 1 ||
        !spec.groups[0].action_space.is_discrete()) {
      std::string has = std::to_string(spec.groups.size()) + " group(s)";
      if (spec.groups.size() == 1) has += " whose actions are " + spec.groups[0].action_space.to_string();
      throw InputError(std::string("algo ") + net_variant_name(variant) + ": networked algorithms support an env with " +
                       "one learning group of Discrete agents (such as cacc/catchup); env " + spec.name + " has " + has);
    }
    const auto& group = spec.groups[0];
    const int agents = static_cast<int>(group.num_agents());
    const ParamValues& env_params = setup.factory->params();
    comm::Topology topology = make_topology(env_params, agents);
    const comm::ChannelConfig channel = comm::channel_config(env_params);
    NetworkedModelOptions o;
    o.variant = variant;
    o.agents = agents;
    o.slots = topology.slots;
    o.obs_size = group.obs_size();
    o.actions = group.action_space.n();
    o.fc = m_.fc;
    o.hidden = m_.hidden;
    o.own_action_input = p_.own_action_input;
    NetworkedModel model(o);
    model->to(setup_.device);
    if (m_.share_parameters || p_.same_initial_weights) {
      torch::NoGradGuard no_grad;
      for (auto& p : model->parameters()) p.copy_(p.narrow(0, 0, 1).expand_as(p));
    }
    team_ = std::make_shared<NetworkedTeam>(model, topology, channel,
                                            p_.critic_channel == "clean" ? clean_channel() : channel,
                                            setup_.device);
    optimizer_ = std::make_unique<torch::optim::RMSprop>(
        model->parameters(), torch::optim::RMSpropOptions(p_.lr).alpha(p_.rmsp_alpha).eps(p_.rmsp_epsilon));
    discount_ = spatial_discount_matrix(team_->topology(), p_.spatial_discount).to(setup_.device);
    if (p_.value_norm) {
      value_norm_ = nn::ValueNorm();
      value_norm_->to(setup_.device);
    }
    state_ = team_->initial_state(env_.num_envs());
    for (int64_t k = 0; k < env_.num_envs(); ++k) team_->restart_channels(state_, k, episode_seed(k));
    replay_ = std::make_unique<nn::TensorChannel>(channel, topology, env_.num_envs(), model->message_size(), setup_.device);
    if (variant == NetVariant::kConsensus) {
      int64_t size = 0;
      for (const auto& p : consensus_parameters()) size += p[0].numel();
      consensus_ = std::make_unique<nn::TensorChannel>(
          p_.consensus_channel == "clean" ? clean_channel() : channel, topology, 1, size, setup_.device);
      consensus_->restart(0, derive_seed(setup.seed, kChannelStream, 3));
    }
  }

  int64_t env_steps() const override { return env_steps_; }
  int64_t gradient_updates() const override { return env_steps_ / (env_.num_envs() * p_.rollout_steps) * p_.epochs; }

  std::vector<std::string> stat_names() const override {
    std::vector<std::string> names;
    for (const char* s : {"policy_loss", "value_loss", "entropy", "grad_norm"}) names.push_back(std::string(s) + "/" + group());
    return names;
  }

  std::map<std::string, double> iterate() override {
    collect();
    return update();
  }

  rl::EpisodeStats take_episode_stats() override { return tally_.take(); }
  int64_t pending_episodes() const override { return tally_.pending(); }

  std::vector<std::shared_ptr<policy::Actor>> actors() override { return {team_policy(team_)}; }

  std::string non_finite_parameter() override {
    for (const auto& p : team_->model()->named_parameters()) {
      if (!torch::isfinite(p.value()).all().item<bool>()) return p.key() + " of group " + group();
    }
    return "";
  }

  nlohmann::json model_json(size_t) override {
    return policy::networked_options_to_json(team_->model()->options());
  }

  void save(torch::serialize::OutputArchive& archive) override {
    torch::serialize::OutputArchive model, optimizer, acting;
    team_->model()->save(model);
    optimizer_->save(optimizer);
    archive.write("model/" + group(), model);
    archive.write("optimizer/" + group(), optimizer);
    save_acting_state(acting, state_);
    if (consensus_) consensus_->save(acting, "consensus");
    if (value_norm_) {
      torch::serialize::OutputArchive norm;
      value_norm_->save(norm);
      archive.write("value_norm", norm);
    }
    // The step acting computed ahead (its value bootstraps the last update) has drawn from the
    // channels and torch's generator already: it is part of the state.
    acting.write("carried", torch::tensor(carried_ ? 1 : 0));
    if (carried_) save_step(acting, *carried_);
    archive.write("acting", acting);
  }

  void load(torch::serialize::InputArchive& archive) override {
    torch::serialize::InputArchive model, optimizer, acting;
    archive.read("model/" + group(), model);
    archive.read("optimizer/" + group(), optimizer);
    archive.read("acting", acting);
    team_->model()->load(model);
    optimizer_->load(optimizer);
    load_acting_state(acting, state_, setup_.device);
    if (consensus_) consensus_->load(acting, "consensus");
    if (value_norm_) {
      torch::serialize::InputArchive norm;
      archive.read("value_norm", norm);
      value_norm_->load(norm);
    }
    if (state_.h.sizes() != std::vector<int64_t>{env_.num_envs(), team_->model()->options().agents,
                                                 team_->model()->options().hidden}) {
      throw InputError("checkpoint's acting state does not match num_envs and the model");
    }
    torch::Tensor carried;
    acting.read("carried", carried);
    carried_.reset();
    if (carried.item<int64_t>()) carried_ = load_step(acting);
  }

  nlohmann::json save_state() const override {
    nlohmann::json out;
    rl::save_envs_and_tally(env_, tally_, env_steps_, out);
    return out;
  }

  void load_state(const nlohmann::json& state) override {
    rl::load_envs_and_tally(state, "runner state", env_, tally_, env_steps_);
  }

 private:
  struct Step {
    TeamStep team;
    torch::Tensor rewards;     // [B, A]
    torch::Tensor ended;       // [B] float
    torch::Tensor terminated;  // [B, A] float
  };

  std::string group() const { return setup_.spec.groups[0].name; }
  // The seed of the episode env k runs now (its channels are restarted from it).
  uint64_t episode_seed(int64_t k) const {
    return derive_seed(env_.seed(), kChannelStream, static_cast<uint64_t>(env_.episode_number(k)));
  }

  void collect() {
    rollout_.clear();
    const int64_t steps = p_.rollout_steps;
    auto obs = [&] { return policy::obs_tensor(env_, 0, setup_.device); };
    if (!carried_) carried_ = team_->forward(state_, obs(), false);
    for (int64_t t = 0; t < steps; ++t) {
      Step s;
      s.team = std::move(*carried_);
      policy::write_actions(env_, 0, s.team.actions);
      env_.step();
      env_steps_ += env_.num_envs();
      s.rewards = policy::reward_tensor(env_, 0).to(torch::kFloat32).to(setup_.device);
      auto ended = policy::episode_ended_tensor(env_);
      s.ended = ended.to(torch::kFloat32).to(setup_.device);
      s.terminated = policy::terminated_tensor(env_, 0).to(torch::kFloat32).to(setup_.device);
      tally_.add_step(env_, env_steps_);
      team_->advance(state_, s.team, ended, [&](int64_t k) { return episode_seed(k); });
      rollout_.push_back(std::move(s));
      carried_ = team_->forward(state_, obs(), false);
    }
  }

  // The rollout's logits [T, B, A, n] and values [T, B, A], unrolled again with gradients from the
  // state acting started from, replaying the recorded channel randomness.
  std::pair<torch::Tensor, torch::Tensor> unroll() {
    auto& model = team_->model();
    const TeamStep& first = rollout_.front().team;
    torch::Tensor h = first.h0, c = first.c0, h_msg = first.h_msg0;
    if (model->uses_messages()) replay_->set_state(*first.messages0);
    std::vector<torch::Tensor> logits, values;
    for (const Step& s : rollout_) {
      const TeamStep& t = s.team;
      torch::Tensor messages;
      if (model->uses_messages()) messages = replay_->transmit(model->message(h_msg), t.message_draw);
      const auto keep = 1.0 - t.start;
      std::tie(h, c) = model->core(t.obs, t.fp_received, t.own_fp, messages, replay_->slot_mask(), h * keep, c * keep);
      h_msg = h;
      logits.push_back(model->logits(h));
      values.push_back(model->value(h, t.actions_received));
    }
    return {torch::stack(logits), torch::stack(values)};
  }

  // The critics' outputs as values (value_norm: mapped back from the normalised scale).
  torch::Tensor as_value(const torch::Tensor& critic) const {
    return value_norm_ ? value_norm_->denormalize(critic) : critic;
  }

  // Returns and advantages [T, B, A] of the rollout, given its critics' outputs (no gradient).
  std::pair<torch::Tensor, torch::Tensor> returns_and_advantages(const torch::Tensor& critic) {
    torch::NoGradGuard no_grad;
    std::vector<torch::Tensor> r, ended, terminated;
    for (const Step& s : rollout_) {
      r.push_back(s.rewards);
      ended.push_back(s.ended);
      terminated.push_back(s.terminated);
    }
    auto rewards = torch::matmul(torch::stack(r), discount_) / p_.reward_divisor;
    auto done = torch::stack(ended).unsqueeze(-1);  // [T, B, 1]
    const double gamma = p_.gamma, lambda = p_.gae_lambda;
    // What follows a termination: nothing, or the last reward for ever.
    auto after_end = p_.terminal_value == "last_reward" && gamma < 1
                         ? torch::stack(terminated) * rewards * (gamma / (1.0 - gamma))
                         : torch::zeros_like(rewards);
    // lambda = 1: A_t = R_t - V_t with R_t = r_t + gamma R_{t+1} (1 - done_t), R_T = V(s_T).
    const auto v = as_value(critic);
    const auto continues = 1.0 - done;
    auto next_values = rl::bootstrap_values(torch::cat({v, as_value(carried_->value).unsqueeze(0)}),
                                            torch::zeros_like(v), continues, torch::zeros_like(continues));
    auto advantages = rl::gae_advantages(rewards + after_end, v, next_values, continues, gamma, lambda);
    auto returns = advantages + v;
    if (p_.normalize_advantages) advantages = rl::standardize_advantages(advantages);
    return {returns, advantages};
  }

  std::map<std::string, double> update() {
    std::vector<torch::Tensor> acts, probs;
    for (const Step& s : rollout_) {
      acts.push_back(s.team.actions);
      probs.push_back(s.team.probs);
    }
    auto actions = torch::stack(acts).unsqueeze(-1);  // [T, B, A, 1]
    const int64_t epochs = p_.epochs;
    const double clip = p_.clip;
    torch::Tensor acting_log_prob;  // the ratio's denominator, for clip > 0
    if (clip > 0) acting_log_prob = torch::stack(probs).gather(-1, actions).squeeze(-1).log();
    torch::Tensor returns, advantages, target;  // target: what the critics regress
    std::map<std::string, double> stats;
    for (int64_t epoch = 0; epoch < epochs; ++epoch) {
      auto [logit, value] = unroll();
      if (epoch == 0) {
        std::tie(returns, advantages) = returns_and_advantages(value.detach());
        target = returns;
        if (value_norm_) {
          value_norm_->update(returns);
          target = value_norm_->normalize(returns);
        }
      }
      auto log_probs = torch::log_softmax(logit, -1);
      auto chosen = log_probs.gather(-1, actions).squeeze(-1);
      auto entropy = -(log_probs.exp() * log_probs).sum(-1);
      // Means over time and envs, per agent; the team's loss sums the agents'.
      const std::vector<int64_t> time_and_envs = {0, 1};
      auto policy_loss = clip > 0 ? -rl::clipped_surrogate(chosen, acting_log_prob, advantages, clip).mean(time_and_envs)
                                  : -(chosen * advantages).mean(time_and_envs);
      auto value_loss = 0.5 * p_.value_coef * (target - value).pow(2).mean(time_and_envs);
      auto mean_entropy = entropy.mean(time_and_envs);
      auto loss = (policy_loss + value_loss - p_.entropy_coef * mean_entropy).sum();
      optimizer_->zero_grad();
      loss.backward();
      if (m_.share_parameters) share_gradients();
      // net_ia2c and net_ia2c_fp clip per agent (the reference's one optimiser per agent), the
      // joint policies over the team.
      const bool per_agent = variant_ == NetVariant::kIa2c || variant_ == NetVariant::kFingerprint;
      const double norm = rl::clip_stacked_grad_norm(team_->model()->parameters(), team_->model()->options().agents,
                                                     p_.max_grad_norm, per_agent);
      optimizer_->step();
      if (epoch == 0) {  // the figures at the policy that collected the rollout
        std::string g("/");  // appended, not "/" + group(): GCC 12's stringop-overflow false positive
        g += group();
        stats = {{"policy_loss" + g, policy_loss.sum().item<double>()},
                 {"value_loss" + g, value_loss.sum().item<double>()},
                 {"entropy" + g, mean_entropy.mean().item<double>()},
                 {"grad_norm" + g, norm}};
      }
    }
    if (consensus_) {
      for (int64_t round = 0; round < p_.consensus_rounds; ++round) consensus_step();
    }
    rollout_.clear();
    return stats;
  }

  // Every agent's gradient becomes the agents' mean, so weights that start equal stay equal.
  void share_gradients() {
    torch::NoGradGuard no_grad;
    for (auto& p : team_->model()->parameters()) {
      if (p.grad().defined()) p.grad().copy_(p.grad().mean(0, true).expand_as(p));
    }
  }

  std::vector<torch::Tensor> consensus_parameters() const {
    return p_.consensus_scope == "all" ? team_->model()->parameters()
                                                          : team_->model()->lstm_parameters();
  }

  void consensus_step() {
    torch::NoGradGuard no_grad;
    auto params = consensus_parameters();
    const int64_t agents = team_->model()->options().agents;
    std::vector<torch::Tensor> flat;
    for (const auto& p : params) flat.push_back(p.reshape({agents, -1}));
    auto weights = torch::cat(flat, 1);  // [A, P]
    auto received = consensus_->transmit(weights.unsqueeze(0), consensus_->draw())[0];  // [A, K, P]
    auto averaged = consensus_average(weights, received, consensus_->slot_mask().squeeze(-1));
    int64_t offset = 0;
    for (auto& p : params) {
      const int64_t n = p[0].numel();
      p.copy_(averaged.slice(1, offset, offset + n).reshape(p.sizes()));
      offset += n;
    }
  }

  NetVariant variant_;
  algos::LearnerSetup setup_;
  const NetworkedParams p_;
  const NetworkedModelParams m_;
  VectorEnv env_;
  rl::EpisodeTally tally_;
  int64_t env_steps_ = 0;
  std::shared_ptr<NetworkedTeam> team_;
  std::unique_ptr<torch::optim::RMSprop> optimizer_;
  torch::Tensor discount_;
  ActingState state_;
  std::optional<TeamStep> carried_;
  std::vector<Step> rollout_;
  std::unique_ptr<nn::TensorChannel> replay_, consensus_;
  nn::ValueNorm value_norm_{nullptr};
};

// Until this covey, a run directory's config.toml held the networks' sizes and parameter sharing
// in [algo_params] (its [model] section, the on-policy family's, went unread), PPO's passes as
// update_epochs and clip_ratio, and the reward divisor as reward_norm.
const std::vector<config::RenamedKey>& networked_renamed_keys() {
  static const std::vector<config::RenamedKey> keys = {
      {"algo_params.update_epochs", "algo_params.epochs"},
      {"algo_params.clip_ratio", "algo_params.clip"},
      {"algo_params.reward_norm", "algo_params.reward_divisor"},
      {"algo_params.fc", "model.fc"},
      {"algo_params.hidden", "model.hidden"},
      {"algo_params.share_parameters", "model.share_parameters"},
  };
  return keys;
}
// Options no shipped config or study used (docs/results/networked_trials.md has the trials).
const std::vector<config::RemovedKey>& networked_removed_keys() {
  static const std::vector<config::RemovedKey> keys = {
      {"algo_params.lr_decay_steps", "0"},
      {"algo_params.entropy_decay_steps", "0"},
      {"algo_params.reward_scale", "fixed"},
  };
  return keys;
}

AlgorithmEntry entry(const char* name, const char* summary) {
  const NetVariant v = parse_net_variant(name);
  return {{name, summary, "networked", false, networked_table(v).defs(), networked_model_table().defs(), networked_renamed_keys(),
           networked_removed_keys()},
          [v](const algos::TrainingSetup& s) -> std::unique_ptr<algos::TrainingAlgorithm> {
            return std::make_unique<NetworkedTraining>(v, s);
          }};
}

}  // namespace

std::vector<AlgorithmEntry> networked_algorithms() {
  return {
      entry("net_ia2c", "networked IA2C: per-agent LSTM actor-critics on neighbourhood observations, "
                        "spatially discounted rewards, critics see neighbours' actions (deeprl_network ia2c)"),
      entry("net_ia2c_fp", "networked IA2C with neighbours' policy fingerprints (deeprl_network ia2c_fp, FPrint)"),
      entry("consensusnet", "per-agent LSTM actor-critics whose LSTM weights are averaged with the neighbours' "
                            "after every update (deeprl_network ia2c_cu / ma2c_cu)"),
      entry("neurcomm", "NeurComm: observations, fingerprints and neighbours' hidden states as messages "
                        "(deeprl_network ma2c_nc)"),
      entry("commnet", "CommNet: the mean of the neighbours' hidden states added to the input (deeprl_network ma2c_ic3)"),
      entry("dial", "DIAL: learned messages from the neighbours' hidden states (deeprl_network ma2c_dial)"),
  };
}

}  // namespace covey::algos
