#include "covey/policy/fixed_policy.h"

#include <algorithm>

#include <torch/torch.h>

#include "covey/core/error.h"
#include "covey/policy/acting.h"
#include "covey/policy/policy.h"

namespace covey::policy {

namespace {

class CheckpointPolicy final : public ScriptedPolicy {
 public:
  CheckpointPolicy(std::string name, nn::GroupActorCritic model) : name_(std::move(name)), model_(std::move(model)) {}
  const std::string& name() const override { return name_; }

  void act(VectorEnv& env, int group, std::span<FastRandom> /*rngs*/) const override {
    torch::InferenceMode inference;
    auto obs = policy::obs_tensor(env, group, torch::kCPU);
    auto mask = policy::action_mask_tensor(env, group, torch::kCPU);
    policy::write_actions(env, group, model_->policy(model_->actor_input(obs), mask).mode());
  }

 private:
  std::string name_;
  mutable nn::GroupActorCritic model_;  // acting runs its forward, which torch's modules do not mark const
};

}  // namespace

std::shared_ptr<const ScriptedPolicy> make_fixed_policy(const std::string& policy, const std::string& env,
                                                        const AgentGroup& group) {
  const std::string prefix = "checkpoint:";
  if (policy.rfind(prefix, 0) != 0) {
    const auto names = scripted_policy_names(env, group.name);
    if (std::find(names.begin(), names.end(), policy) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError("not a policy of group " + group.name + " of " + env + " (" + list + ", or checkpoint:<path>)");
    }
    return make_scripted_policy(policy);
  }
  const std::string path = policy.substr(prefix.size());
  const std::string where = "policy \"" + policy + "\" of group " + group.name;
  const Policy loaded = Policy::load(path);
  for (size_t g = 0; g < loaded.num_groups(); ++g) {
    if (loaded.group_name(g) != group.name) continue;
    if (!loaded.learned(g) || loaded.networked(g)) {
      throw InputError(where + ": " + loaded.checkpoint() + " did not learn group " + group.name +
                       " with a network of its own (only a learned, non-networked group can act here)");
    }
    if (loaded.recurrent(g)) {
      throw InputError(where + ": " + loaded.checkpoint() + " has a recurrent network for it, which a fixed group "
                       "cannot carry yet");
    }
    nn::GroupActorCritic model = loaded.model(g);
    const nn::ActorCriticOptions& o = model->options();
    if (o.num_agents != group.num_agents() || o.obs_size != group.obs_size() || o.action_space != group.action_space) {
      throw InputError(where + ": the network of " + loaded.checkpoint() + " (" + std::to_string(o.num_agents) +
                       " agents, observation size " + std::to_string(o.obs_size) + ") does not fit this env's group (" +
                       std::to_string(group.num_agents()) + " agents, observation size " +
                       std::to_string(group.obs_size()) + ", or another action space)");
    }
    return std::make_shared<CheckpointPolicy>(policy, model);
  }
  throw InputError(where + ": " + loaded.checkpoint() + " has no group " + group.name);
}

}  // namespace covey::policy
