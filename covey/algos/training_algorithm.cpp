#include "covey/algos/training_algorithm.h"

namespace covey::algos {

std::vector<std::shared_ptr<policy::Actor>> group_actors(const std::vector<rl::GroupControl>& control,
                                                     const std::vector<nn::GroupActorCritic>& models,
                                                     torch::Device device) {
  std::vector<std::shared_ptr<policy::Actor>> out;
  size_t learner = 0;
  for (const auto& c : control) {
    out.push_back(c.learns ? policy::model_actor(models[learner++], device) : policy::scripted_actor(c.scripted));
  }
  return out;
}

std::string first_non_finite_parameter(const std::vector<nn::GroupActorCritic>& models, const EnvSpec& spec,
                                       const std::vector<int>& learning_groups) {
  for (size_t i = 0; i < models.size(); ++i) {
    for (const auto& p : models[i]->named_parameters()) {
      if (!torch::isfinite(p.value()).all().item<bool>()) return p.key() + " of group " + spec.groups[learning_groups[i]].name;
    }
  }
  return "";
}

}  // namespace covey::algos
