// PolicyLoader: how a checkpoint's learned group turns back into something that acts, so that the
// deployment Policy (covey/policy/policy.h) names no algorithm. There are two forms: a
// GroupActorCritic (what every family but the networked one saves: an on-policy actor, a
// value-based agent network, a MADDPG-family actor) and a networked team
// (covey/policy/networked_team.h). find_policy_loader() picks the one a model entry belongs to.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/env/registry.h"
#include "covey/nn/actor_critic.h"
#include "covey/policy/actor.h"

namespace covey::policy {

// A learned group as a checkpoint gives it back: a model that acts with one forward per step
// (Policy::act serves it directly), or a stateful team with its own deployment form.
struct LoadedPolicy {
  nn::GroupActorCritic model{nullptr};
  std::shared_ptr<TeamPolicy> team;
  std::shared_ptr<torch::nn::Module> network;  // the networks either acts with (what a policy file saves)
};

// accepts(model) says whether a policy.json "model" entry is this family's; load() reads its
// networks from the group's archive, acting on envs made by `factory`, on `device` (InputError
// naming `where` for a bad entry; torch's own errors for a bad archive).
struct PolicyLoader {
  std::function<bool(const nlohmann::json& model)> accepts;
  std::function<LoadedPolicy(const nlohmann::json& model, torch::serialize::InputArchive& archive,
                             const EnvFactory& factory, torch::Device device, const std::string& where)>
      load;
};

// The loader whose accepts() takes `model`; InputError naming `where` when none does.
const PolicyLoader& find_policy_loader(const nlohmann::json& model, const std::string& where);

// A policy.json "model" entry that is nn::options_to_json of a GroupActorCritic; it accepts any
// entry (find_policy_loader() asks it last).
PolicyLoader group_actor_critic_loader();

}  // namespace covey::policy
