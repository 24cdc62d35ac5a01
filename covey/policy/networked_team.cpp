#include "covey/policy/networked_team.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "covey/comm/shared_observations.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/spaces.h"
#include "covey/policy/acting.h"

namespace covey::policy {

comm::Topology make_topology(const ParamValues& env, int agents) {
  if (env.get_choice("comm_topology") == "range") {
    throw InputError("networked algorithms need a fixed graph: comm_topology must be none, chain, all or adjacency, "
                     "not range");
  }
  return comm::fixed_topology(env, agents);
}

ActingState NetworkedTeam::initial_state(int64_t envs) const {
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

void NetworkedTeam::restart_channels(ActingState& s, int64_t env, uint64_t episode_seed) const {
  s.messages->restart(env, derive_seed(episode_seed, kChannelStream, 0));
  s.fingerprints->restart(env, derive_seed(episode_seed, kChannelStream, 1));
  s.actions->restart(env, derive_seed(episode_seed, kChannelStream, 2));
}

TeamStep NetworkedTeam::forward(ActingState& s, const torch::Tensor& obs, bool greedy) {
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

// Each copy of a message or fingerprint to each neighbour is one release.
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

namespace {

// The deployment form: acting on raw observations of M envs.
class NetworkedTeamActor final : public TeamActor {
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

  torch::Tensor act(const torch::Tensor& obs, bool sample) override {
    if (acted_) throw InputError("networked actor: act() twice without stepped() between");
    if (!obs.defined() || obs.sizes() != std::vector<int64_t>{envs_, agents(), obs_size()}) {
      throw InputError("networked actor: observations must have shape " +
                       shape_to_string({envs_, agents(), obs_size()}) + ", got " +
                       (obs.defined() ? shape_text(obs) : std::string("none")));
    }
    torch::InferenceMode inference;
    step_ = team_->forward(state_, obs.to(state_.h.device(), torch::kFloat32), true);
    acted_ = true;
    if (!sample) return step_.actions.to(torch::kCPU, torch::kInt64);
    const auto probs = step_.probs.to(torch::kCPU, torch::kFloat32);
    return torch::multinomial(probs.reshape({-1, probs.size(-1)}), 1).reshape({envs_, agents()}).to(torch::kInt64);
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
class NetworkedEvalPolicy final : public TeamPolicy {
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
    step_ = team_->forward(state_, obs_tensor(env, group, state_.h.device()), true);
    for (auto& s : steps_) ++s;
    if (stochastic) {
      write_sampled_actions(env, group, step_.probs, rngs);
      // The neighbours' critics are not consulted while evaluating; the fingerprints that follow
      // are the policy's probabilities either way.
    } else {
      write_actions(env, group, step_.actions);
    }
  }
  void stepped(const VectorEnv& env) override {
    torch::InferenceMode inference;
    auto ended = episode_ended_tensor(env);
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

  std::unique_ptr<TeamActor> team_actor(int64_t envs, uint64_t seed) const override {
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

}  // namespace

std::shared_ptr<TeamPolicy> team_policy(std::shared_ptr<NetworkedTeam> team) {
  return std::make_shared<NetworkedEvalPolicy>(std::move(team));
}

namespace {

LoadedPolicy load_networked_policy(const nlohmann::json& model, torch::serialize::InputArchive& archive,
                                   const EnvFactory& factory, torch::Device device, const std::string& where) {
  const NetworkedModelOptions o = networked_options_from_json(model, where);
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
  loaded.network = net.ptr();
  loaded.team = team_policy(std::make_shared<NetworkedTeam>(net, topology, channel, channel, device));
  return loaded;
}

}  // namespace

PolicyLoader networked_policy_loader() {
  return {is_networked_model, load_networked_policy};
}

}  // namespace covey::policy

