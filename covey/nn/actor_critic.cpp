#include "covey/nn/actor_critic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::nn {

namespace {
int64_t copies_of(const ActorCriticOptions& o) { return o.share_parameters ? 1 : o.num_agents; }

SetEncoderOptions encoder_options(const ActorCriticOptions& o) {
  const EntityEncoderOptions& e = o.encoder;
  if (o.agent_id || o.input_norm) {
    throw InputError(std::string("model: a set encoder (") + e.kind + ") cannot be combined with " +
                     (o.agent_id ? "agent_id" : "input_norm") +
                     ": it would tie the network to one team size and entity layout");
  }
  SetEncoderOptions s;
  s.kind = parse_set_encoder(e.kind);
  s.max_entities = e.entities;
  s.features = e.features;
  s.kinds = e.kinds;
  s.self_slot = e.self_slot;
  s.embed = e.embed;
  s.hidden = o.hidden;
  s.vector_attention = e.vector_attention;
  s.heads = e.heads;
  s.copies = copies_of(o);
  s.activation = o.activation;
  return s;
}
}  // namespace

GroupActorCriticImpl::GroupActorCriticImpl(const ActorCriticOptions& options) : options_(options) {
  const int64_t id = options.num_agents;
  SetEncoderOptions encoder;
  int64_t actor_in = options.obs_size + (options.agent_id ? id : 0);
  if (options.encoder.enabled()) {
    encoder = encoder_options(options);
    actor_in = set_encoder_out_size(encoder);
  }
  const int64_t critic_in = options.centralised_critic
                                ? options.state_size + (options.critic_agent_id ? id : 0)
                                : actor_in;
  const bool discrete = options.action_space.is_discrete();
  MlpOptions a;
  a.in = actor_in;
  a.hidden = options.hidden;
  a.layers = options.layers;
  a.out = discrete ? options.action_space.n() : options.action_space.size();
  a.activation = options.activation;
  a.input_layer_norm = options.input_layer_norm;
  a.out_gain = 0.01;  // MAPPO: small last-layer gain, so the initial policy is near uniform
  a.copies = copies_of(options);
  MlpOptions c = a;
  c.in = critic_in;
  c.out = 1;
  c.out_gain = 1.0;
  if (options.recurrent) {
    // MLP body (its last layer is the GRU's input layer), GRU, then the head with the gain the
    // plain network's last layer has.
    const double hidden_gain = options.activation == Activation::kRelu ? std::sqrt(2.0) : 5.0 / 3.0;
    const int64_t actor_out = a.out;
    for (MlpOptions* o : {&a, &c}) {
      o->layers = std::max<int64_t>(0, options.layers - 1);
      o->out = options.hidden;
      o->out_gain = hidden_gain;
    }
    // Built in this order (the initial weights are drawn in it, so golden updates depend on it).
    actor_gru_ = register_module("actor_gru", StackedGru(a.copies, options.hidden, options.hidden));
    if (options.critic) critic_gru_ = register_module("critic_gru", StackedGru(a.copies, options.hidden, options.hidden));
    actor_head_ = register_module("actor_head", StackedLinear(a.copies, options.hidden, actor_out, 0.01));
    if (options.critic) critic_head_ = register_module("critic_head", StackedLinear(a.copies, options.hidden, 1, 1.0));
  }
  actor_ = register_module("actor", Mlp(a));
  if (options.critic) critic_ = register_module("critic", Mlp(c));
  if (!discrete) {
    log_std_ = register_parameter(
        "log_std", torch::full({a.copies, options.action_space.size()}, options.init_log_std));
  }
  if (options.input_norm) {
    obs_stats_ = register_module("obs_stats", RunningMeanStd(std::vector<int64_t>{options.obs_size}));
    if (options.state_size > 0) {
      state_stats_ = register_module("state_stats", RunningMeanStd(std::vector<int64_t>{options.state_size}));
    }
  }
  if (options.value_norm) value_norm_ = register_module("value_norm", ValueNorm());
  if (options.encoder.enabled()) {
    actor_encoder_ = register_module("actor_encoder", SetEncoder(encoder));
    if (options.critic && !options.centralised_critic) {
      critic_encoder_ = register_module("critic_encoder", SetEncoder(encoder));
    }
  }
}

bool GroupActorCriticImpl::reads_any_team_size() const {
  return options_.encoder.enabled() && options_.encoder.kind != "concat" && options_.share_parameters &&
         !options_.agent_id;
}

torch::Tensor GroupActorCriticImpl::with_agent_id(const torch::Tensor& x) const {
  const int64_t m = x.size(0), n = options_.num_agents;
  auto eye = torch::eye(n, x.options()).unsqueeze(0).expand({m, n, n});
  return torch::cat({x, eye}, -1);
}

torch::Tensor GroupActorCriticImpl::actor_input(const torch::Tensor& obs) const {
  auto x = options_.input_norm ? obs_stats_->normalize(obs) : obs;
  return options_.agent_id ? with_agent_id(x) : x;
}

torch::Tensor GroupActorCriticImpl::critic_input(const torch::Tensor& obs, const torch::Tensor& state) const {
  if (!options_.centralised_critic) {
    auto x = options_.input_norm ? obs_stats_->normalize(obs) : obs;
    return options_.agent_id ? with_agent_id(x) : x;
  }
  auto s = options_.input_norm ? state_stats_->normalize(state) : state;
  auto per_agent = s.unsqueeze(1).expand({s.size(0), options_.num_agents, s.size(1)});
  return options_.critic_agent_id ? with_agent_id(per_agent) : per_agent.contiguous();
}

void GroupActorCriticImpl::update_input_stats(const torch::Tensor& obs, const torch::Tensor& state) {
  if (!options_.input_norm) return;
  obs_stats_->update(obs);
  if (state_stats_) state_stats_->update(state);
}

torch::Tensor GroupActorCriticImpl::to_copies(const torch::Tensor& x) const {
  if (options_.share_parameters) return x.reshape({1, -1, x.size(-1)});
  return x.permute({1, 0, 2});
}

torch::Tensor GroupActorCriticImpl::from_copies(const torch::Tensor& y, int64_t rows, int64_t agents) const {
  if (options_.share_parameters) return y.reshape({rows, agents, y.size(-1)});
  return y.permute({1, 0, 2});
}

torch::Tensor GroupActorCriticImpl::as_rows(const torch::Tensor& x) const {
  std::vector<int64_t> shape = x.sizes().vec();
  std::vector<int64_t> rows;
  if (options_.share_parameters) {
    rows = {shape[0] * shape[1] * shape[2], 1};
  } else {
    rows = {shape[0] * shape[1], shape[2]};
  }
  rows.insert(rows.end(), shape.begin() + 3, shape.end());
  return x.reshape(rows);
}

torch::Tensor GroupActorCriticImpl::run(SetEncoder& encoder, Mlp& body, StackedGru& gru, StackedLinear& head,
                                        const torch::Tensor& x, const torch::Tensor& h, torch::Tensor* h_out) {
  const int64_t rows = x.size(0), agents = x.size(1);
  auto in = to_copies(x);
  if (encoder) {
    // The packed rows [C, N, E * (F + 2)]: F features, the mask bit, the kind index.
    // Any number of entities where the encoder reads any (reads_any_team_size()).
    const int64_t f = options_.encoder.features;
    auto set = in.reshape({in.size(0), in.size(1), -1, f + 2});
    in = encoder->forward(set.narrow(-1, 0, f), set.select(-1, f + 1).round().to(torch::kLong),
                          set.select(-1, f) > 0.5);
  }
  auto y = body->forward(in);
  if (!options_.recurrent) return from_copies(y, rows, agents);
  y = options_.activation == Activation::kRelu ? torch::relu(y) : torch::tanh(y);
  auto h_next = gru->forward(y, to_copies(h));
  if (h_out) *h_out = from_copies(h_next, rows, agents);
  return from_copies(head->forward(h_next), rows, agents);
}

torch::Tensor GroupActorCriticImpl::actor_out(const torch::Tensor& actor_in, const torch::Tensor& h,
                                              torch::Tensor* h_out) {
  auto y = run(actor_encoder_, actor_, actor_gru_, actor_head_, actor_in, h, h_out);
  if (!options_.bounded || options_.action_space.is_discrete()) return y;
  const auto& space = options_.action_space;
  auto low = torch::tensor(space.low(), y.options()), high = torch::tensor(space.high(), y.options());
  return low + (high - low) * (torch::tanh(y) + 1.0) * 0.5;
}

ActionDistribution GroupActorCriticImpl::distribution(const torch::Tensor& out, const torch::Tensor& action_mask) const {
  if (options_.action_space.is_discrete()) return ActionDistribution::categorical(out, action_mask);
  // log_std_ [C, d] -> broadcast over the agent dimension: [A or 1, d] (and any leading ones).
  return ActionDistribution::gaussian(out, log_std_);
}

ActionDistribution GroupActorCriticImpl::policy(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                                const torch::Tensor& h, torch::Tensor* h_out) {
  return distribution(actor_out(actor_in, h, h_out), action_mask);
}

torch::Tensor GroupActorCriticImpl::value(const torch::Tensor& critic_in, const torch::Tensor& h, torch::Tensor* h_out) {
  if (!options_.critic) throw std::logic_error("value() on a network built without a critic");
  return run(critic_encoder_, critic_, critic_gru_, critic_head_, critic_in, h, h_out).squeeze(-1);
}

namespace {
// Steps a recurrent network over a sequence [L, S, A', d], zeroing the state after step k where
// continues[k] is 0; returns the per-step outputs stacked, [L, S, A', out].
template <class Step>
torch::Tensor unroll(const torch::Tensor& x, const torch::Tensor& h0, const torch::Tensor& continues, Step&& step) {
  std::vector<torch::Tensor> outs;
  torch::Tensor h = h0;
  for (int64_t k = 0; k < x.size(0); ++k) {
    if (k > 0) h = h * continues[k - 1].unsqueeze(-1);
    torch::Tensor next;
    outs.push_back(step(x[k], h, &next));
    h = next;
  }
  return torch::stack(outs);
}
}  // namespace

torch::Tensor GroupActorCriticImpl::unroll_actor_output(const torch::Tensor& actor_in, const torch::Tensor& h0,
                                                        const torch::Tensor& continues) {
  return unroll(actor_in, h0, continues, [&](const torch::Tensor& x, const torch::Tensor& h, torch::Tensor* h_out) {
    return actor_out(x, h, h_out);
  });
}

ActionDistribution GroupActorCriticImpl::unroll_policy(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                                       const torch::Tensor& h0, const torch::Tensor& continues) {
  return distribution(unroll_actor_output(actor_in, h0, continues), action_mask);
}

torch::Tensor GroupActorCriticImpl::unroll_value(const torch::Tensor& critic_in, const torch::Tensor& h0,
                                                 const torch::Tensor& continues) {
  if (!options_.critic) throw std::logic_error("unroll_value() on a network built without a critic");
  return unroll(critic_in, h0, continues, [&](const torch::Tensor& x, const torch::Tensor& h, torch::Tensor* h_out) {
    return run(critic_encoder_, critic_, critic_gru_, critic_head_, x, h, h_out);
  }).squeeze(-1);
}

torch::Tensor GroupActorCriticImpl::as_sequences(const torch::Tensor& x, int64_t length) const {
  std::vector<int64_t> shape = x.sizes().vec();
  const int64_t t = shape[0], b = shape[1], a = shape[2];
  std::vector<int64_t> split = {t / length, length};
  split.insert(split.end(), shape.begin() + 1, shape.end());
  auto y = x.reshape(split);  // [T / L, L, B, A, ...]
  std::vector<int64_t> order = {1, 0};
  for (int64_t d = 2; d < y.dim(); ++d) order.push_back(d);
  y = y.permute(order);  // [L, T / L, B, A, ...]
  std::vector<int64_t> out = {length};
  if (options_.share_parameters) {
    out.push_back(t / length * b * a);
    out.push_back(1);
  } else {
    out.push_back(t / length * b);
    out.push_back(a);
  }
  out.insert(out.end(), shape.begin() + 3, shape.end());
  return y.reshape(out);
}

torch::Tensor GroupActorCriticImpl::values(const torch::Tensor& value_out) const {
  return options_.value_norm ? value_norm_->denormalize(value_out) : value_out;
}

std::vector<torch::Tensor> GroupActorCriticImpl::actor_parameters() {
  auto p = actor_->parameters();
  if (actor_encoder_) {
    for (auto& t : actor_encoder_->parameters()) p.push_back(t);
  }
  if (options_.recurrent) {
    for (auto& t : actor_gru_->parameters()) p.push_back(t);
    for (auto& t : actor_head_->parameters()) p.push_back(t);
  }
  if (log_std_.defined()) p.push_back(log_std_);
  return p;
}

std::vector<torch::Tensor> GroupActorCriticImpl::critic_parameters() {
  if (!options_.critic) return {};
  auto p = critic_->parameters();
  if (critic_encoder_) {
    for (auto& t : critic_encoder_->parameters()) p.push_back(t);
  }
  if (options_.recurrent) {
    for (auto& t : critic_gru_->parameters()) p.push_back(t);
    for (auto& t : critic_head_->parameters()) p.push_back(t);
  }
  return p;
}

}  // namespace covey::nn
