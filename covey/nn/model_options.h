// ActorCriticOptions: what a GroupActorCritic (covey/nn/actor_critic.h) is built from, and its
// JSON form, a checkpoint's policy.json "model" entry. Without LibTorch, so that the checkpoint
// harness (fuzz/) parses policy.json as covey does.
//
// options_from_json() validates every field, naming it after `where`: sizes within
// [1, kMaxModelSize] (state_size and layers from 0; layers at most kMaxModelLayers), a Discrete
// or Box action space, an encoder whose set fills obs_size exactly; a valid entry reads back what
// options_to_json() wrote. An entry without "encoder" (every checkpoint before encoders) has none.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/spaces.h"

namespace covey::nn {

enum class Activation { kRelu, kTanh };
Activation parse_activation(const std::string& name);  // "relu" | "tanh"
const char* activation_name(Activation a);

// The largest size (units, inputs, agents, actions) a model entry may give, and the most hidden
// layers: far past any model covey trains, and small enough that a corrupt entry cannot make the
// loader allocate a network of terabytes before the archive says it does not fit.
inline constexpr int64_t kMaxModelSize = 1 << 20;
inline constexpr int64_t kMaxModelLayers = 64;

// A set encoder (covey/nn/set_encoder.h) in front of the actor and of a local critic: each reads
// the group's packed entity set, obs_size = entities * (features + 2) (the env parameter
// observation = "entities", covey/env/entity_observations.h), and feeds its output to the MLP.
struct EntityEncoderOptions {
  std::string kind = "none";  // none | concat | mean | are | gat
  int64_t entities = 0;       // E
  int64_t features = 0;       // F
  int64_t kinds = 1;          // K
  bool self_slot = true;      // entity 0 is the agent itself
  int64_t embed = 64;
  bool vector_attention = false;
  int64_t heads = 1;
  bool enabled() const { return kind != "none"; }
};

struct ActorCriticOptions {
  int64_t num_agents = 1;
  int64_t obs_size = 1;
  int64_t state_size = 0;
  Space action_space = Space::discrete(2);
  int64_t hidden = 64;
  int64_t layers = 2;
  Activation activation = Activation::kRelu;
  bool input_layer_norm = true;
  bool share_parameters = true;
  bool agent_id = false;          // append the agent's one-hot to the actor's input
  bool centralised_critic = false;  // critic reads the global state instead of the observation
  bool critic_agent_id = true;    // centralised critic: append the agent's one-hot to the state
  double init_log_std = -0.6931471805599453;  // Box actions: log(0.5)
  bool input_norm = false;
  bool value_norm = true;
  bool recurrent = false;
  // false: no critic at all (a value-based learner's agent network, whose actor outputs are its
  // Q-values); value() and critic_parameters() then have nothing to give.
  bool critic = true;
  // Box actions only: the actor's output passes through tanh, mapped onto the Box's bounds,
  // low + (high - low) (tanh(y) + 1) / 2 (a deterministic policy's action: MADDPG, DDPG, MATD3).
  bool bounded = false;
  EntityEncoderOptions encoder{};
};

// The options as JSON (a checkpoint's policy.json) and back; from_json throws InputError naming
// the bad field.
nlohmann::json options_to_json(const ActorCriticOptions& options);
ActorCriticOptions options_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace covey::nn
