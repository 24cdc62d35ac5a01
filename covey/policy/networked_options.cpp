#include "covey/policy/networked_options.h"

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/nn/model_options.h"

namespace covey::policy {

NetVariant parse_net_variant(const std::string& algo) {
  if (algo == "net_ia2c") return NetVariant::kIa2c;
  if (algo == "net_ia2c_fp") return NetVariant::kFingerprint;
  if (algo == "consensusnet") return NetVariant::kConsensus;
  if (algo == "neurcomm") return NetVariant::kNeurComm;
  if (algo == "commnet") return NetVariant::kCommNet;
  if (algo == "dial") return NetVariant::kDial;
  throw InputError("'" + algo + "' is not a networked algorithm");
}

const char* net_variant_name(NetVariant v) {
  switch (v) {
    case NetVariant::kIa2c: return "net_ia2c";
    case NetVariant::kFingerprint: return "net_ia2c_fp";
    case NetVariant::kConsensus: return "consensusnet";
    case NetVariant::kNeurComm: return "neurcomm";
    case NetVariant::kCommNet: return "commnet";
    case NetVariant::kDial: return "dial";
  }
  return "?";
}

bool is_networked_model(const nlohmann::json& model) { return model.is_object() && model.contains("networked"); }

nlohmann::json networked_options_to_json(const NetworkedModelOptions& o) {
  return {{"networked", net_variant_name(o.variant)}, {"agents", o.agents}, {"slots", o.slots},
          {"obs_size", o.obs_size}, {"actions", o.actions}, {"fc", o.fc}, {"hidden", o.hidden},
          {"own_action_input", o.own_action_input}};
}

NetworkedModelOptions networked_options_from_json(const nlohmann::json& model, const std::string& where) {
  auto integer = [&](const char* key, int64_t min) {
    return json_integer_in(json_field(model, key, where), min, nn::kMaxModelSize, where + "." + key);
  };
  NetworkedModelOptions o;
  const std::string variant = json_string(json_field(model, "networked", where), where + ".networked");
  try {
    o.variant = parse_net_variant(variant);
  } catch (const InputError& e) {
    throw InputError(where + ".networked: " + e.what());
  }
  o.agents = integer("agents", 1);
  o.slots = integer("slots", 0);
  o.obs_size = integer("obs_size", 1);
  o.actions = integer("actions", 1);
  o.fc = integer("fc", 1);
  o.hidden = integer("hidden", 1);
  o.own_action_input = json_bool(json_field(model, "own_action_input", where), where + ".own_action_input");
  return o;
}

}  // namespace covey::policy
