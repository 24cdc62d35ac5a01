// PolicyLoader: how an algorithm family turns a checkpoint's learned group back into something that
// acts, so that the deployment Policy (covey/train/policy.h) names no algorithm. The registry
// (covey/algos/registry.h) lists one loader per family and finds the one a model entry belongs to.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/env/registry.h"
#include "covey/nn/actor_critic.h"
#include "covey/rl/actor.h"

namespace covey::algos {

// A learned group as a checkpoint gives it back: a model that acts with one forward per step
// (Policy::act serves it directly), or a stateful team with its own deployment form.
struct LoadedPolicy {
  nn::GroupActorCritic model{nullptr};
  std::shared_ptr<rl::TeamPolicy> team;
};

// accepts(model) says whether a policy.json "model" entry is this family's; load() reads its
// networks from the group's archive, acting on envs made by `factory`, on `device` (InputError
// naming `where` for a bad entry; torch's own errors for a bad archive).
struct PolicyLoader {
  std::string family;
  std::function<bool(const nlohmann::json& model)> accepts;
  std::function<LoadedPolicy(const nlohmann::json& model, torch::serialize::InputArchive& archive,
                             const EnvFactory& factory, torch::Device device, const std::string& where)>
      load;
};

}  // namespace covey::algos
