#include "covey/nn/model_options.h"

#include <vector>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::nn {

Activation parse_activation(const std::string& name) {
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  throw InputError("activation '" + name + "' is not one of relu|tanh");
}

const char* activation_name(Activation a) { return a == Activation::kRelu ? "relu" : "tanh"; }

nlohmann::json options_to_json(const ActorCriticOptions& o) {
  nlohmann::json space;
  if (o.action_space.is_discrete()) {
    space = {{"type", "Discrete"}, {"n", o.action_space.n()}};
  } else {
    space = {{"type", "Box"}, {"low", o.action_space.low()}, {"high", o.action_space.high()},
             {"shape", o.action_space.shape()}};
  }
  nlohmann::json j = {{"num_agents", o.num_agents},
          {"obs_size", o.obs_size},
          {"state_size", o.state_size},
          {"action_space", space},
          {"hidden", o.hidden},
          {"layers", o.layers},
          {"activation", activation_name(o.activation)},
          {"input_layer_norm", o.input_layer_norm},
          {"share_parameters", o.share_parameters},
          {"agent_id", o.agent_id},
          {"centralised_critic", o.centralised_critic},
          {"critic_agent_id", o.critic_agent_id},
          {"init_log_std", o.init_log_std},
          {"input_norm", o.input_norm},
          {"value_norm", o.value_norm},
          {"recurrent", o.recurrent},
          {"critic", o.critic},
          {"bounded", o.bounded}};
  if (o.encoder.enabled()) {
    const EntityEncoderOptions& e = o.encoder;
    j["encoder"] = {{"kind", e.kind},         {"entities", e.entities}, {"features", e.features},
                    {"kinds", e.kinds},       {"self_slot", e.self_slot}, {"embed", e.embed},
                    {"vector_attention", e.vector_attention}, {"heads", e.heads}};
  }
  return j;
}

namespace {

EntityEncoderOptions encoder_from_json(const nlohmann::json& j, const std::string& where, int64_t obs_size) {
  auto get_int = [&](const char* key, int64_t min) {
    return json_integer_in(json_field(j, key, where), min, kMaxModelSize, where + "." + key);
  };
  auto get_bool = [&](const char* key) { return json_bool(json_field(j, key, where), where + "." + key); };
  EntityEncoderOptions e;
  e.kind = json_string(json_field(j, "kind", where), where + ".kind");
  if (e.kind != "concat" && e.kind != "mean" && e.kind != "are" && e.kind != "gat") {
    throw InputError(where + ".kind '" + e.kind + "' is not one of concat|mean|are|gat");
  }
  e.entities = get_int("entities", 1);
  e.features = get_int("features", 1);
  e.kinds = get_int("kinds", 1);
  e.self_slot = get_bool("self_slot");
  e.embed = get_int("embed", 1);
  e.vector_attention = get_bool("vector_attention");
  e.heads = get_int("heads", 1);
  if (e.embed % e.heads != 0) {
    throw InputError(where + ".heads " + std::to_string(e.heads) + " does not divide embed " + std::to_string(e.embed));
  }
  if (e.entities * (e.features + 2) != obs_size) {
    throw InputError(where + ": " + std::to_string(e.entities) + " entities of " + std::to_string(e.features) +
                     " features pack into " + std::to_string(e.entities * (e.features + 2)) +
                     " observation values, but obs_size is " + std::to_string(obs_size));
  }
  return e;
}

}  // namespace

ActorCriticOptions options_from_json(const nlohmann::json& j, const std::string& where) {
  auto get_int = [&](const char* key, int64_t min, int64_t max = kMaxModelSize) {
    return json_integer_in(json_field(j, key, where), min, max, where + "." + key);
  };
  auto get_bool = [&](const char* key) { return json_bool(json_field(j, key, where), where + "." + key); };
  ActorCriticOptions o;
  o.num_agents = get_int("num_agents", 1);
  o.obs_size = get_int("obs_size", 1);
  o.state_size = get_int("state_size", 0);
  o.hidden = get_int("hidden", 1);
  o.layers = get_int("layers", 0, kMaxModelLayers);
  o.activation = parse_activation(json_string(json_field(j, "activation", where), where + ".activation"));
  o.input_layer_norm = get_bool("input_layer_norm");
  o.share_parameters = get_bool("share_parameters");
  o.agent_id = get_bool("agent_id");
  o.centralised_critic = get_bool("centralised_critic");
  o.critic_agent_id = get_bool("critic_agent_id");
  o.init_log_std = json_number(json_field(j, "init_log_std", where), where + ".init_log_std");
  o.input_norm = get_bool("input_norm");
  o.value_norm = get_bool("value_norm");
  o.recurrent = json_optional_field(j, "recurrent", where) ? get_bool("recurrent") : false;
  o.critic = json_optional_field(j, "critic", where) ? get_bool("critic") : true;  // older checkpoints have one
  o.bounded = json_optional_field(j, "bounded", where) ? get_bool("bounded") : false;
  if (json_optional_field(j, "encoder", where)) {
    o.encoder = encoder_from_json(json_field(j, "encoder", where), where + ".encoder", o.obs_size);
  }
  const auto& space = json_field(j, "action_space", where);
  const std::string sw = where + ".action_space";
  const std::string type = json_string(json_field(space, "type", sw), sw + ".type");
  if (type == "Discrete") {
    o.action_space = Space::discrete(json_integer_in(json_field(space, "n", sw), 1, kMaxModelSize, sw + ".n"));
  } else if (type == "Box") {
    auto low = json_numbers(json_field(space, "low", sw), sw + ".low");
    auto high = json_numbers(json_field(space, "high", sw), sw + ".high");
    std::vector<int64_t> shape;
    for (const auto& d : json_array(json_field(space, "shape", sw), sw + ".shape")) {
      shape.push_back(json_integer(d, sw + ".shape[]"));
    }
    try {
      o.action_space = Space::box(std::vector<float>(low.begin(), low.end()),
                                  std::vector<float>(high.begin(), high.end()), shape);
    } catch (const InputError& e) {
      throw InputError(sw + ": " + e.what());
    }
  } else {
    throw InputError(sw + ".type '" + type + "' is not Discrete or Box");
  }
  return o;
}

}  // namespace covey::nn
