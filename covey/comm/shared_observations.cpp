#include "covey/comm/shared_observations.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/env/registry.h"

namespace covey::comm {

std::vector<ParamDef> comm_params() {
  return {
      ParamDef::choice("comm_topology", "none", {"none", "chain", "all", "adjacency", "range"},
                       "share observations over a channel: none, chain (agents in order), all, adjacency (the "
                       "graph comm_adjacency gives), or range"),
      ParamDef::text("comm_adjacency", "",
                     "adjacency: who hears whom, receivers in order separated by ';', each the comma-separated "
                     "agents it hears, in slot order (\"1; 0,2; 1\" is a chain of 3)"),
      ParamDef::integer("comm_hops", 1, 1, 64, "chain: agents within this many places are neighbours"),
      ParamDef::real("comm_range", 1.0, 0.0, 1e9, "range: agents within this distance are neighbours"),
      ParamDef::integer("comm_slots", 0, 0, 1024, "range: neighbour slots K, nearest first (0: every other agent)"),
      ParamDef::choice("comm_noise", "none", {"none", "laplace", "gaussian"}, "noise on every transmitted copy"),
      ParamDef::real("comm_noise_scale", 0.0, 0.0, 1e9, "Laplace scale b or Gaussian standard deviation"),
      ParamDef::real("comm_epsilon", 0.0, 0.0, 1e9,
                     "> 0: epsilon-differential privacy per release, Laplace b = 2*comm_clip*d/epsilon"),
      ParamDef::real("comm_clip", 0.0, 0.0, 1e9, "> 0: clip each transmitted element to [-clip, clip]"),
      ParamDef::integer("comm_delay", 0, 0, 1000, "steps between sending and arrival"),
      ParamDef::real("comm_drop", 0.0, 0.0, 1.0, "probability that an arriving copy is lost"),
      ParamDef::choice("comm_drop_fill", "last", {"last", "zeros"}, "a lost copy becomes the last one received, or zeros"),
  };
}

Topology fixed_topology(const ParamValues& p, int agents) {
  const std::string& kind = p.get_choice("comm_topology");
  if (kind == "range") throw InputError("comm_topology=range has no fixed graph: it follows the agents' positions");
  if (kind == "all") return all_to_all_topology(agents);
  if (kind == "adjacency") return parse_adjacency(p.get_text("comm_adjacency"), agents, "comm_adjacency");
  return chain_topology(agents, static_cast<int>(p.get_int("comm_hops")));
}

ChannelConfig channel_config(const ParamValues& p) {
  ChannelConfig c;
  const std::string& noise = p.get_choice("comm_noise");
  c.noise = noise == "laplace" ? ChannelConfig::Noise::kLaplace
            : noise == "gaussian" ? ChannelConfig::Noise::kGaussian
                                  : ChannelConfig::Noise::kNone;
  c.scale = p.get_double("comm_noise_scale");
  c.epsilon = p.get_double("comm_epsilon");
  c.clip = p.get_double("comm_clip");
  c.delay = static_cast<int>(p.get_int("comm_delay"));
  c.drop = p.get_double("comm_drop");
  c.drop_to_zeros = p.get_choice("comm_drop_fill") == "zeros";
  return c;
}

namespace {

int64_t shared_obs_size(const EnvSpec& spec) {
  const int64_t d = spec.groups.at(0).obs_size();
  for (const auto& g : spec.groups) {
    if (g.obs_size() != d) {
      throw InputError("comm_topology: every group must have one observation size to share observations; " + spec.name +
                       "'s group " + g.name + " has " + std::to_string(g.obs_size()) + ", " + spec.groups[0].name +
                       " has " + std::to_string(d));
    }
  }
  return d;
}

class SharedObservationEnv final : public Env {
 public:
  SharedObservationEnv(std::unique_ptr<Env> inner, const ParamValues& p)
      : inner_(std::move(inner)),
        agents_(static_cast<int>(inner_->spec().num_agents())),
        d_(static_cast<int>(shared_obs_size(inner_->spec()))),
        range_(p.get_choice("comm_topology") == "range"),
        range_distance_(p.get_double("comm_range")),
        channel_(channel_config(p), agents_, d_),
        inner_out_(inner_->spec()) {
    const EnvSpec& inner_spec = inner_->spec();
    if (!range_) {
      topology_ = fixed_topology(p, agents_);
    } else {
      if (inner_spec.position_dim <= 0) {
        throw InputError("comm_topology=range needs an env that reports positions; " + inner_spec.name + " does not");
      }
      const int64_t slots = p.get_int("comm_slots");
      topology_.agents = agents_;
      topology_.slots = slots == 0 ? agents_ - 1 : static_cast<int>(slots);
      topology_.senders.assign(static_cast<size_t>(agents_) * topology_.slots, -1);
    }
    const int k = topology_.slots;
    spec_ = inner_spec;
    for (auto& g : spec_.groups) {
      g.obs_shape = {static_cast<int64_t>(d_) * (1 + k) + k};
      // A received copy is measured as the receiver's own observation (the groups that share
      // observations have one size); the slot masks are structure.
      const std::vector<float> own = g.obs_scale;
      for (int m = 0; m < k; ++m) g.obs_scale.insert(g.obs_scale.end(), own.begin(), own.end());
      g.obs_scale.insert(g.obs_scale.end(), static_cast<size_t>(k), 0.0f);
    }
    private_ = std::isfinite(channel_.epsilon_per_release());
    if (private_) {
      spec_.metrics.push_back({"comm_epsilon_release", "epsilon of one release of an agent's observation"});
      spec_.metrics.push_back(
          {"comm_epsilon_episode", "largest epsilon any agent has spent this episode (basic composition)"});
    }
    own_.assign(static_cast<size_t>(agents_) * d_, 0.0f);
    received_.assign(static_cast<size_t>(agents_) * k * d_, 0.0f);
    mask_.assign(static_cast<size_t>(agents_) * k, 0);
    active_.assign(static_cast<size_t>(agents_), 0);
    live_senders_.reserve(static_cast<size_t>(agents_) * k);
  }

  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    ask_entities(out);
    inner_->reset(seed, inner_out_.slot);
    channel_.reset(seed);
    share();
    write(out, false);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    ask_entities(out);
    inner_->step(actions, inner_out_.slot);
    share();
    write(out, true);
  }

  void observe(const OutputSlot& out) const override {
    ask_entities(out);
    inner_->observe(inner_out_.slot);
    write(out, false);
  }

  nlohmann::json step_facts() const override { return inner_->step_facts(); }
  // The world is the inner env's; what the channel delivered is not drawn.
  nlohmann::json frame() const override { return inner_->frame(); }

  nlohmann::json save_state() const override {
    return {{"env", inner_->save_state()}, {"channel", channel_.save_state()}, {"received", received_}, {"mask", mask_}};
  }

  void load_state(const nlohmann::json& state) override {
    if (!state.is_object() || !state.contains("channel")) {
      // A recorded start of the env itself: the channel starts fresh and carries one round.
      inner_->load_state(state);
      channel_.reset(0);
      inner_->observe(inner_out_.slot);
      share();
      return;
    }
    Channel channel = channel_;
    channel.load_state(json_field(state, "channel", ""));
    const auto received = json_numbers(json_field(state, "received", ""), "received", static_cast<long>(received_.size()));
    const auto mask = json_numbers(json_field(state, "mask", ""), "mask", static_cast<long>(mask_.size()));
    try {
      inner_->load_state(json_field(state, "env", ""));
    } catch (const InputError& e) {
      throw InputError(std::string("env: ") + e.what());  // the wrapped env's message names the field inside
    }
    channel_ = std::move(channel);
    std::copy(received.begin(), received.end(), received_.begin());
    for (size_t k = 0; k < mask.size(); ++k) mask_[k] = mask[k] != 0;
  }

 private:
  // The inner env writes entities only when our consumer reads them (the slot says so), so a
  // wrapped env that nobody reads entities from pays nothing for them either.
  void ask_entities(const OutputSlot& out) const {
    for (size_t g = 0; g < out.groups.size(); ++g) {
      auto& in = inner_out_.groups[g];
      GroupOutputs& slot = inner_out_.slot.groups[g];
      const bool want = out.groups[g].entities != nullptr && !in.entity_mask.empty();
      slot.entities = want ? in.entities.data() : nullptr;
      slot.entity_mask = want ? in.entity_mask.data() : nullptr;
      slot.entity_kind = want ? in.entity_kind.data() : nullptr;
    }
  }

  // Gathers every agent's own observation (global order) and sends it to its neighbours.
  void share() {
    const EnvSpec& s = inner_->spec();
    int a = 0;
    for (size_t g = 0; g < s.groups.size(); ++g) {
      const int64_t n = s.groups[g].num_agents();
      std::memcpy(own_.data() + static_cast<size_t>(a) * d_, inner_out_.groups[g].obs.data(), n * d_ * sizeof(float));
      a += static_cast<int>(n);
    }
    if (range_) {
      range_limited_senders(inner_out_.positions.data(), agents_, static_cast<int>(s.position_dim), range_distance_,
                            topology_.slots, topology_.senders.data(), near_);
    }
    // An inactive agent (an empty slot, or one whose flight has ended) sends and receives nothing.
    const int32_t* senders = topology_.senders.data();
    bool all_active = true;
    a = 0;
    for (size_t g = 0; g < s.groups.size(); ++g) {
      for (uint8_t active : inner_out_.groups[g].active) active_[a++] = active;
    }
    for (int j = 0; j < agents_; ++j) all_active = all_active && active_[j];
    if (!all_active) {
      const int k = topology_.slots;
      live_senders_.assign(topology_.senders.begin(), topology_.senders.end());
      for (int j = 0; j < agents_; ++j) {
        for (int m = 0; m < k; ++m) {
          int32_t& from = live_senders_[static_cast<size_t>(j) * k + m];
          if (!active_[j] || (from >= 0 && !active_[from])) from = -1;
        }
      }
      senders = live_senders_.data();
    }
    channel_.transmit(own_.data(), senders, topology_.slots, received_.data(), mask_.data());
  }

  void write(const OutputSlot& out, bool stepped) const {
    const EnvSpec& s = inner_->spec();
    const int k = topology_.slots;
    const int64_t size = static_cast<int64_t>(d_) * (1 + k) + k;
    int a = 0;
    for (size_t g = 0; g < s.groups.size(); ++g) {
      const auto& in = inner_out_.groups[g];
      const GroupOutputs& o = out.groups[g];
      const int64_t n = s.groups[g].num_agents();
      for (int64_t j = 0; j < n; ++j, ++a) {
        float* obs = o.obs + j * size;
        std::memcpy(obs, in.obs.data() + j * d_, d_ * sizeof(float));
        std::memcpy(obs + d_, received_.data() + static_cast<size_t>(a) * k * d_, static_cast<size_t>(k) * d_ * sizeof(float));
        for (int m = 0; m < k; ++m) obs[d_ + k * d_ + m] = mask_[static_cast<size_t>(a) * k + m];
        o.active[j] = in.active[j];
        if (stepped) {
          o.reward[j] = in.reward[j];
          o.terminated[j] = in.terminated[j];
          o.truncated[j] = in.truncated[j];
        }
      }
      if (o.action_mask) std::copy(in.action_mask.begin(), in.action_mask.end(), o.action_mask);
      if (o.entities) {
        std::copy(in.entities.begin(), in.entities.end(), o.entities);
        std::copy(in.entity_mask.begin(), in.entity_mask.end(), o.entity_mask);
        std::copy(in.entity_kind.begin(), in.entity_kind.end(), o.entity_kind);
      }
    }
    std::copy(inner_out_.state.begin(), inner_out_.state.end(), out.state);
    std::copy(inner_out_.metrics.begin(), inner_out_.metrics.end(), out.metrics);
    if (private_) {
      double spent = 0;
      for (int j = 0; j < agents_; ++j) spent = std::max(spent, channel_.epsilon_spent(j));
      out.metrics[inner_out_.metrics.size()] = channel_.epsilon_per_release();
      out.metrics[inner_out_.metrics.size() + 1] = spent;
    }
    if (out.positions) std::copy(inner_out_.positions.begin(), inner_out_.positions.end(), out.positions);
    if (stepped) *out.episode_end = inner_out_.episode_end;
  }

  std::unique_ptr<Env> inner_;
  int agents_;
  int d_;
  bool range_;
  double range_distance_;
  Topology topology_;
  Channel channel_;
  bool private_ = false;
  EnvSpec spec_;
  mutable EnvOutputs inner_out_;
  std::vector<float> own_, received_;
  std::vector<uint8_t> mask_;
  std::vector<uint8_t> active_;         // [agents], global order, at the last share()
  std::vector<int32_t> live_senders_;  // the senders without inactive agents
  std::vector<std::pair<double, int>> near_;
};

}  // namespace

std::unique_ptr<Env> with_shared_observations(std::unique_ptr<Env> env, const ParamValues& params) {
  if (!params.get_text("comm_adjacency").empty() && params.get_choice("comm_topology") != "adjacency") {
    throw InputError("comm_adjacency is set but comm_topology=" + params.get_choice("comm_topology") +
                     " ignores it; use comm_topology=adjacency");
  }
  if (params.get_choice("comm_topology") == "none") return env;
  return std::make_unique<SharedObservationEnv>(std::move(env), params);
}

namespace {
// Outermost of the wrappers so far: neighbours receive what the agent observed.
const EnvWrapperRegistrar registered({"shared_observations", 100, comm_params(), with_shared_observations});
}  // namespace

}  // namespace covey::comm
