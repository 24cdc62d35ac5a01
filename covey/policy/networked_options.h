// NetworkedModelOptions: what a networked team's NetworkedModel (covey/policy/networked_model.h)
// is built from, and its JSON form, a checkpoint's policy.json "model" entry (the one with a
// "networked" key). Without LibTorch, so that the checkpoint harness (fuzz/) parses policy.json as
// covey does.
//
// networked_options_from_json() validates every field, naming it after `where`: the variant is a
// networked algorithm's name, sizes lie within [1, nn::kMaxModelSize] (slots from 0); a valid
// entry reads back what networked_options_to_json() wrote.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace covey::policy {

enum class NetVariant { kIa2c, kFingerprint, kConsensus, kNeurComm, kCommNet, kDial };
NetVariant parse_net_variant(const std::string& algo);  // registry name -> variant
const char* net_variant_name(NetVariant v);

struct NetworkedModelOptions {
  NetVariant variant = NetVariant::kIa2c;
  int64_t agents = 1;
  int64_t slots = 0;    // K neighbour slots
  int64_t obs_size = 1;
  int64_t actions = 2;
  int64_t fc = 64;      // num_fc
  int64_t hidden = 64;  // num_lstm
  // dial: the one-hot of the agent's own previous greedy action (argmax of its fingerprint) joins
  // the LSTM's input, as in the reference. Off, the greedy action no longer feeds itself back.
  bool own_action_input = true;
};

// Whether a policy.json "model" entry is a networked team's (it has a "networked" key).
bool is_networked_model(const nlohmann::json& model);
nlohmann::json networked_options_to_json(const NetworkedModelOptions& options);
NetworkedModelOptions networked_options_from_json(const nlohmann::json& model, const std::string& where);

}  // namespace covey::policy
