// A networked learner's acting state and its carried step in a checkpoint archive (covey/algos/
// networked/learner.cpp saves them so that a resumed run continues exactly).
#pragma once

#include <string>

#include <torch/torch.h>

#include "covey/policy/networked_team.h"

namespace covey::algos {

// The family's code names the team's types as its own.
using policy::ActingState;
using policy::kChannelStream;
using policy::clean_channel;
using policy::make_topology;
using policy::NetVariant;
using policy::net_variant_name;
using policy::NetworkedModel;
using policy::NetworkedModelOptions;
using policy::NetworkedTeam;
using policy::parse_net_variant;
using policy::team_policy;
using policy::TeamStep;

// Tensors that may be undefined, and a TeamStep, in a checkpoint archive (under "step/...").
void save_tensor(torch::serialize::OutputArchive& a, const std::string& name, const torch::Tensor& t);
torch::Tensor load_tensor(torch::serialize::InputArchive& a, const std::string& name);
void save_step(torch::serialize::OutputArchive& archive, TeamStep t);
// An ActingState's tensors and channels; load_acting_state moves the tensors to `device`.
void save_acting_state(torch::serialize::OutputArchive& archive, const ActingState& s);
void load_acting_state(torch::serialize::InputArchive& archive, ActingState& s, torch::Device device);
TeamStep load_step(torch::serialize::InputArchive& archive);

}  // namespace covey::algos
