#include "covey/algos/networked/networked.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "covey/algos/networked/model.h"
#include "covey/comm/channel.h"
#include "covey/comm/shared_observations.h"
#include "covey/comm/topology.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/spaces.h"
#include "covey/nn/normalizers.h"
#include "covey/nn/tensor_channel.h"
#include "covey/rl/acting.h"
#include "covey/rl/advantages.h"
#include "covey/rl/losses.h"

namespace covey::algos {

torch::Tensor spatial_discount_matrix(int64_t agents, double alpha) {
  auto w = torch::empty({agents, agents});
  for (int64_t j = 0; j < agents; ++j) {
    for (int64_t i = 0; i < agents; ++i) w[j][i] = std::pow(alpha, static_cast<double>(std::llabs(i - j)));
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

constexpr uint64_t kChannelStream = 0x6e65742d636f6d6dULL;  // "net-comm"

// The graph the agents exchange over: the env's comm topology, or CACC's chain of comm_hops when
// the env shares no observations.
comm::Topology make_topology(const ParamValues& env, int agents) {
  if (env.get_choice("comm_topology") == "range") {
    throw InputError("networked algorithms need a fixed graph: comm_topology must be none, chain, all or adjacency, "
                     "not range");
  }
  return comm::fixed_topology(env, agents);
}

comm::ChannelConfig clean_channel() { return comm::ChannelConfig{}; }

// Acting state of a team over B envs.
struct ActingState {
  torch::Tensor h, c, h_msg;   // [B, A, H]; h_msg: the last hidden state, before episode resets
  torch::Tensor fingerprint;   // [B, A, n_a]: the policy of the previous step (uniform at a start)
  torch::Tensor start;         // [B, 1, 1]: 1 where the coming step starts an episode
  std::unique_ptr<nn::TensorChannel> messages, fingerprints, actions;
};

// One forward of the team at the current observation, and what it needs to be replayed.
struct TeamStep {
  // The state it started from (the first step of a rollout replays from here).
  torch::Tensor h0, c0, h_msg0, start;
  std::optional<nn::ChannelState> messages0;
  torch::Tensor obs, fp_received, own_fp, actions_received, probs, actions, value, h, c;
  nn::ChannelDraw message_draw;
};

class NetworkedTeam {
 public:
  NetworkedTeam(NetworkedModel model, comm::Topology topology, comm::ChannelConfig channel,
                comm::ChannelConfig critic_channel, torch::Device device)
      : model_(std::move(model)),
        topology_(std::move(topology)),
        channel_(channel),
        critic_channel_(critic_channel),
        device_(device) {}

  NetworkedModel& model() { return model_; }
  const NetworkedModel& model() const { return model_; }
  const comm::Topology& topology() const { return topology_; }
  const comm::ChannelConfig& channel() const { return channel_; }

  ActingState initial_state(int64_t envs) const {
    const auto& o = model_->options();
    auto f = torch::TensorOptions().device(device_);
    ActingState s;
    s.h = torch::zeros({envs, o.agents, o.hidden}, f);
    s.c = torch::zeros_like(s.h);
    s.h_msg = torch::zeros_like(s.h);
    s.fingerprint = torch::full({envs, o.agents, o.actions}, 1.0 / static_cast<double>(o.actions), f);
    s.start = torch::ones({envs, 1, 1}, f);
    s.messages = std::make_unique<nn::TensorChannel>(channel_, topology_, envs, model_->message_size(), device_);
    s.fingerprints = std::make_unique<nn::TensorChannel>(channel_, topology_, envs, o.actions, device_);
    s.actions = std::make_unique<nn::TensorChannel>(critic_channel_, topology_, envs, o.actions, device_);
    return s;
  }

  void restart_channels(ActingState& s, int64_t env, uint64_t episode_seed) const {
    s.messages->restart(env, derive_seed(episode_seed, kChannelStream, 0));
    s.fingerprints->restart(env, derive_seed(episode_seed, kChannelStream, 1));
    s.actions->restart(env, derive_seed(episode_seed, kChannelStream, 2));
  }

  // greedy: argmax; else sampled with torch's generator (training).
  TeamStep forward(ActingState& s, const torch::Tensor& obs, bool greedy) {
    torch::NoGradGuard no_grad;
    TeamStep t;
    t.h0 = s.h;
    t.c0 = s.c;
    t.h_msg0 = s.h_msg;
    t.start = s.start;
    t.obs = obs.clone();
    auto& m = model_;
    if (m->uses_fingerprints()) t.fp_received = s.fingerprints->transmit(s.fingerprint, s.fingerprints->draw());
    if (m->uses_own_fingerprint()) t.own_fp = s.fingerprint;
    torch::Tensor messages;
    if (m->uses_messages()) {
      t.messages0 = s.messages->state();
      t.message_draw = s.messages->draw();
      messages = s.messages->transmit(m->message(s.h_msg), t.message_draw);
    }
    const auto keep = 1.0 - s.start;
    std::tie(t.h, t.c) = m->core(t.obs, t.fp_received, t.own_fp, messages, s.messages->slot_mask(), s.h * keep,
                                 s.c * keep);
    t.probs = torch::softmax(m->logits(t.h), -1);
    const auto& o = m->options();
    t.actions = greedy ? t.probs.argmax(-1)
                       : torch::multinomial(t.probs.reshape({-1, o.actions}), 1).reshape({t.probs.size(0), o.agents});
    auto one_hot = torch::one_hot(t.actions, o.actions).to(torch::kFloat32);
    t.actions_received = s.actions->transmit(one_hot, s.actions->draw());
    t.value = m->value(t.h, t.actions_received);
    return t;
  }

  // After the env stepped with t.actions: ended [B] (uint8, CPU), episode_seed(k) the seed of env
  // k's next episode.
  template <typename SeedOf>
  void advance(ActingState& s, const TeamStep& t, const torch::Tensor& ended, SeedOf episode_seed) const {
    auto e = ended.to(torch::kFloat32).to(device_).view({-1, 1, 1});
    s.h = t.h;
    s.c = t.c;
    s.h_msg = t.h;
    const double uniform = 1.0 / static_cast<double>(model_->options().actions);
    s.fingerprint = t.probs * (1.0 - e) + uniform * e;
    s.start = e;
    const uint8_t* flags = ended.data_ptr<uint8_t>();
    for (int64_t k = 0; k < ended.size(0); ++k) {
      if (flags[k]) restart_channels(s, k, episode_seed(k));
    }
  }

 private:
  NetworkedModel model_;
  comm::Topology topology_;
  comm::ChannelConfig channel_, critic_channel_;
  torch::Device device_;
};

// Epsilon the most-heard agent spends per step on what a team exchanges while acting (its
// messages and fingerprints, each copy to each neighbour one release); infinite when the channel
// is not private, 0 when the team exchanges nothing.
double team_epsilon_per_step(const NetworkedTeam& team) {
  const auto& model = team.model();
  const comm::Topology& t = team.topology();
  std::vector<int> heard_by(static_cast<size_t>(t.agents), 0);
  for (int32_t sender : t.senders) {
    if (sender >= 0) ++heard_by[sender];
  }
  const int most = t.agents ? *std::max_element(heard_by.begin(), heard_by.end()) : 0;
  if (!std::isfinite(comm::Channel(team.channel(), t.agents, 1).epsilon_per_release())) {
    return std::numeric_limits<double>::infinity();
  }
  double per_copy = 0;
  auto add = [&](int64_t size) {
    per_copy += comm::Channel(team.channel(), t.agents, static_cast<int>(size)).epsilon_per_release();
  };
  if (model->uses_messages()) add(model->message_size());
  if (model->uses_fingerprints()) add(model->options().actions);
  return per_copy * most;
}

// The deployment form: acting on raw observations of M envs.
class NetworkedTeamActor final : public rl::TeamActor {
 public:
  NetworkedTeamActor(std::shared_ptr<NetworkedTeam> team, int64_t envs, uint64_t seed)
      : team_(std::move(team)), envs_(envs), seed_(seed), episodes_(static_cast<size_t>(envs), 0) {
    if (envs < 1) throw InputError("a networked actor needs at least one env, got " + std::to_string(envs));
    state_ = team_->initial_state(envs);
    for (int64_t k = 0; k < envs; ++k) team_->restart_channels(state_, k, episode_seed(k));
  }

  int64_t envs() const override { return envs_; }
  int64_t agents() const override { return team_->model()->options().agents; }
  int64_t obs_size() const override { return team_->model()->options().obs_size; }

  torch::Tensor act(const torch::Tensor& obs) override {
    if (acted_) throw InputError("networked actor: act() twice without stepped() between");
    if (!obs.defined() || obs.sizes() != std::vector<int64_t>{envs_, agents(), obs_size()}) {
      throw InputError("networked actor: observations must have shape " +
                       shape_to_string({envs_, agents(), obs_size()}) + ", got " +
                       (obs.defined() ? shape_text(obs) : std::string("none")));
    }
    torch::InferenceMode inference;
    step_ = team_->forward(state_, obs.to(state_.h.device(), torch::kFloat32), true);
    acted_ = true;
    return step_.actions.to(torch::kCPU, torch::kInt64);
  }

  void stepped(const torch::Tensor& ended) override {
    if (!acted_) throw InputError("networked actor: stepped() before act()");
    if (!ended.defined() || ended.dim() != 1 || ended.size(0) != envs_) {
      throw InputError("networked actor: ended must have shape " + shape_to_string({envs_}) + ", got " +
                       (ended.defined() ? shape_text(ended) : std::string("none")));
    }
    torch::InferenceMode inference;
    auto flags = (ended.to(torch::kCPU) != 0).to(torch::kUInt8).contiguous();
    const uint8_t* f = flags.data_ptr<uint8_t>();
    for (int64_t k = 0; k < envs_; ++k) episodes_[k] += f[k];
    team_->advance(state_, step_, flags, [&](int64_t k) { return episode_seed(k); });
    acted_ = false;
  }

 private:
  static std::string shape_text(const torch::Tensor& t) { return shape_to_string(t.sizes().vec()); }
  uint64_t episode_seed(int64_t k) const {
    return derive_seed(seed_, kChannelStream, static_cast<uint64_t>(episodes_[k] * envs_ + k));
  }

  std::shared_ptr<NetworkedTeam> team_;
  int64_t envs_;
  uint64_t seed_;
  std::vector<int64_t> episodes_;
  ActingState state_;
  TeamStep step_;
  bool acted_ = false;
};

// Greedy (or sampled) acting in an evaluation.
class NetworkedEvalPolicy final : public rl::TeamPolicy {
 public:
  explicit NetworkedEvalPolicy(std::shared_ptr<NetworkedTeam> team)
      : team_(std::move(team)), epsilon_per_step_(team_epsilon_per_step(*team_)) {}

  void start(const VectorEnv& env, uint64_t seed) override {
    seed_ = seed;
    state_ = team_->initial_state(env.num_envs());
    steps_.assign(static_cast<size_t>(env.num_envs()), 0);
    for (int64_t k = 0; k < env.num_envs(); ++k) team_->restart_channels(state_, k, episode_seed(env.episode_number(k)));
  }
  void act(VectorEnv& env, int group, bool stochastic, std::vector<FastRandom>& rngs) override {
    torch::InferenceMode inference;
    step_ = team_->forward(state_, rl::obs_tensor(env, group, state_.h.device()), true);
    for (auto& s : steps_) ++s;
    if (stochastic) {
      rl::write_sampled_actions(env, group, step_.probs, rngs);
      // The neighbours' critics are not consulted while evaluating; the fingerprints that follow
      // are the policy's probabilities either way.
    } else {
      rl::write_actions(env, group, step_.actions);
    }
  }
  void stepped(const VectorEnv& env) override {
    torch::InferenceMode inference;
    auto ended = rl::episode_ended_tensor(env);
    for (int64_t k = 0; k < env.num_envs(); ++k) {
      if (env.episode_ended()[k]) steps_[k] = 0;
    }
    team_->advance(state_, step_, ended, [&](int64_t k) { return episode_seed(env.episode_number(k)); });
  }

  std::vector<MetricDef> episode_metric_specs() const override {
    if (!std::isfinite(epsilon_per_step_)) return {};
    return {{"team_epsilon_episode",
             "largest epsilon any agent has spent this episode on what the team exchanges while acting "
             "(messages, fingerprints: basic composition, one release per neighbour per step); the env's "
             "comm_epsilon_episode counts the shared observations"}};
  }
  void episode_metrics(int64_t env, double* out) const override {
    out[0] = epsilon_per_step_ * static_cast<double>(steps_[env]);
  }

  std::unique_ptr<rl::TeamActor> team_actor(int64_t envs, uint64_t seed) const override {
    return std::make_unique<NetworkedTeamActor>(team_, envs, seed);
  }

 private:
  uint64_t episode_seed(int64_t episode) const { return derive_seed(seed_, kChannelStream, static_cast<uint64_t>(episode)); }
  std::shared_ptr<NetworkedTeam> team_;
  double epsilon_per_step_;
  ActingState state_;
  TeamStep step_;
  std::vector<int64_t> steps_;  // per env: steps of its current episode
  uint64_t seed_ = 0;
};


void save_tensor(torch::serialize::OutputArchive& a, const std::string& name, const torch::Tensor& t) {
  a.write(name + "/defined", torch::tensor(t.defined() ? 1 : 0));
  if (t.defined()) a.write(name, t);
}
torch::Tensor load_tensor(torch::serialize::InputArchive& a, const std::string& name) {
  torch::Tensor defined;
  a.read(name + "/defined", defined);
  if (defined.item<int64_t>() == 0) return {};
  torch::Tensor t;
  a.read(name, t);
  return t;
}

// Every tensor of a TeamStep, under "step/<name>".
template <typename Archive, typename Visit>
void visit_step(Archive& archive, TeamStep& t, Visit visit) {
  visit(archive, "step/h0", t.h0);
  visit(archive, "step/c0", t.c0);
  visit(archive, "step/h_msg0", t.h_msg0);
  visit(archive, "step/start", t.start);
  visit(archive, "step/obs", t.obs);
  visit(archive, "step/fp_received", t.fp_received);
  visit(archive, "step/own_fp", t.own_fp);
  visit(archive, "step/actions_received", t.actions_received);
  visit(archive, "step/probs", t.probs);
  visit(archive, "step/actions", t.actions);
  visit(archive, "step/value", t.value);
  visit(archive, "step/h", t.h);
  visit(archive, "step/c", t.c);
  visit(archive, "step/draw/noise", t.message_draw.noise);
  visit(archive, "step/draw/arrived", t.message_draw.arrived);
  visit(archive, "step/draw/kept", t.message_draw.kept);
  visit(archive, "step/draw/restart", t.message_draw.restart);
}

void save_step(torch::serialize::OutputArchive& archive, TeamStep t) {
  visit_step(archive, t, [](auto& a, const std::string& name, torch::Tensor& x) { save_tensor(a, name, x); });
  archive.write("step/messages0", torch::tensor(t.messages0 ? 1 : 0));
  if (t.messages0) {
    save_tensor(archive, "step/messages0/last", t.messages0->last);
    archive.write("step/messages0/count", torch::tensor(static_cast<int64_t>(t.messages0->in_flight.size())));
    for (size_t q = 0; q < t.messages0->in_flight.size(); ++q) {
      archive.write("step/messages0/in_flight/" + std::to_string(q), t.messages0->in_flight[q]);
    }
  }
}

TeamStep load_step(torch::serialize::InputArchive& archive) {
  TeamStep t;
  visit_step(archive, t, [](auto& a, const std::string& name, torch::Tensor& x) { x = load_tensor(a, name); });
  torch::Tensor has, count;
  archive.read("step/messages0", has);
  if (has.item<int64_t>()) {
    nn::ChannelState m;
    m.last = load_tensor(archive, "step/messages0/last");
    archive.read("step/messages0/count", count);
    for (int64_t q = 0; q < count.item<int64_t>(); ++q) {
      torch::Tensor x;
      archive.read("step/messages0/in_flight/" + std::to_string(q), x);
      m.in_flight.push_back(x);
    }
    t.messages0 = m;
  }
  return t;
}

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
      throw InputError(std::string("algo ") + net_variant_name(variant) + ": networked algorithms need an env with one " +
                       "learning group of Discrete agents (such as cacc/catchup); " + spec.name + " has " +
                       std::to_string(spec.groups.size()) + " group(s)");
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
    discount_ = spatial_discount_matrix(agents, p_.spatial_discount).to(setup_.device);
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

  std::vector<std::shared_ptr<rl::Actor>> actors() override { return {std::make_shared<NetworkedEvalPolicy>(team_)}; }

  std::string non_finite_parameter() override {
    for (const auto& p : team_->model()->named_parameters()) {
      if (!torch::isfinite(p.value()).all().item<bool>()) return p.key() + " of group " + group();
    }
    return "";
  }

  nlohmann::json model_json(size_t) override {
    const auto& o = team_->model()->options();
    return {{"networked", net_variant_name(o.variant)}, {"agents", o.agents}, {"slots", o.slots},
            {"obs_size", o.obs_size}, {"actions", o.actions}, {"fc", o.fc}, {"hidden", o.hidden},
            {"own_action_input", o.own_action_input}};
  }

  void save(torch::serialize::OutputArchive& archive) override {
    torch::serialize::OutputArchive model, optimizer, acting;
    team_->model()->save(model);
    optimizer_->save(optimizer);
    archive.write("model/" + group(), model);
    archive.write("optimizer/" + group(), optimizer);
    save_tensor(acting, "h", state_.h);
    save_tensor(acting, "c", state_.c);
    save_tensor(acting, "h_msg", state_.h_msg);
    save_tensor(acting, "fingerprint", state_.fingerprint);
    save_tensor(acting, "start", state_.start);
    state_.messages->save(acting, "messages");
    state_.fingerprints->save(acting, "fingerprints");
    state_.actions->save(acting, "actions");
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
    state_.h = load_tensor(acting, "h").to(setup_.device);
    state_.c = load_tensor(acting, "c").to(setup_.device);
    state_.h_msg = load_tensor(acting, "h_msg").to(setup_.device);
    state_.fingerprint = load_tensor(acting, "fingerprint").to(setup_.device);
    state_.start = load_tensor(acting, "start").to(setup_.device);
    state_.messages->load(acting, "messages");
    state_.fingerprints->load(acting, "fingerprints");
    state_.actions->load(acting, "actions");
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
    nlohmann::json out = {{"env", env_.save_state()}, {"env_steps", env_steps_}};
    tally_.save_json(out);
    return out;
  }

  void load_state(const nlohmann::json& state) override {
    const std::string where = "runner state";
    const int64_t steps = json_integer(json_field(state, "env_steps", where), where + ".env_steps");
    tally_.load_json(state, where);
    env_.load_state(json_field(state, "env", where));
    env_steps_ = steps;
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
    auto obs = [&] { return rl::obs_tensor(env_, 0, setup_.device); };
    if (!carried_) carried_ = team_->forward(state_, obs(), false);
    for (int64_t t = 0; t < steps; ++t) {
      Step s;
      s.team = std::move(*carried_);
      rl::write_actions(env_, 0, s.team.actions);
      env_.step();
      env_steps_ += env_.num_envs();
      s.rewards = rl::reward_tensor(env_, 0).to(torch::kFloat32).to(setup_.device);
      auto ended = rl::episode_ended_tensor(env_);
      s.ended = ended.to(torch::kFloat32).to(setup_.device);
      s.terminated = rl::terminated_tensor(env_, 0).to(torch::kFloat32).to(setup_.device);
      tally_.add_step(env_);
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
const std::vector<RenamedKey>& networked_renamed_keys() {
  static const std::vector<RenamedKey> keys = {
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
const std::vector<RemovedKey>& networked_removed_keys() {
  static const std::vector<RemovedKey> keys = {
      {"algo_params.lr_decay_steps", "0"},
      {"algo_params.entropy_decay_steps", "0"},
      {"algo_params.reward_scale", "fixed"},
  };
  return keys;
}

AlgorithmEntry entry(const char* name, const char* summary) {
  const NetVariant v = parse_net_variant(name);
  return {name,
          summary,
          networked_table(v).defs(),
          networked_model_table().defs(),
          networked_renamed_keys(),
          networked_removed_keys(),
          [v](const algos::TrainingSetup& s) -> std::unique_ptr<algos::TrainingAlgorithm> {
            return std::make_unique<NetworkedTraining>(v, s);
          }};
}

}  // namespace

namespace {

LoadedPolicy load_networked_policy(const nlohmann::json& model, torch::serialize::InputArchive& archive,
                                   const EnvFactory& factory, torch::Device device, const std::string& where) {
  auto integer = [&](const char* key) { return json_integer(json_field(model, key, where), where + "." + key); };
  NetworkedModelOptions o;
  o.variant = parse_net_variant(json_string(json_field(model, "networked", where), where + ".networked"));
  o.agents = integer("agents");
  o.slots = integer("slots");
  o.obs_size = integer("obs_size");
  o.actions = integer("actions");
  o.fc = integer("fc");
  o.hidden = integer("hidden");
  o.own_action_input = json_bool(json_field(model, "own_action_input", where), where + ".own_action_input");
  const EnvSpec& spec = factory.spec();
  if (spec.groups.size() != 1 || spec.groups[0].num_agents() != o.agents || spec.groups[0].obs_size() != o.obs_size) {
    throw InputError(where + ": the team (" + std::to_string(o.agents) + " agents observing " +
                     std::to_string(o.obs_size) + " values) does not fit env " + spec.name);
  }
  comm::Topology topology = make_topology(factory.params(), static_cast<int>(o.agents));
  if (topology.slots != o.slots) throw InputError(where + ": the env's graph has " + std::to_string(topology.slots) +
                                                  " neighbour slots, the team " + std::to_string(o.slots));
  NetworkedModel net(o);
  net->load(archive);
  net->to(device);
  const comm::ChannelConfig channel = comm::channel_config(factory.params());
  LoadedPolicy loaded;
  loaded.team = std::make_shared<NetworkedEvalPolicy>(std::make_shared<NetworkedTeam>(net, topology, channel, channel, device));
  return loaded;
}

}  // namespace

PolicyLoader networked_policy_loader() {
  return {"networked", [](const nlohmann::json& model) { return model.is_object() && model.contains("networked"); },
          load_networked_policy};
}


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
