#include "covey/policy/loader.h"

#include <vector>

#include "covey/core/error.h"
#include "covey/policy/networked_team.h"

namespace covey::policy {

PolicyLoader group_actor_critic_loader() {
  return {[](const nlohmann::json&) { return true; },
          [](const nlohmann::json& model, torch::serialize::InputArchive& archive, const EnvFactory& /*factory*/,
             torch::Device device, const std::string& where) {
            LoadedPolicy loaded;
            loaded.model = nn::GroupActorCritic(nn::options_from_json(model, where));
            loaded.model->load(archive);
            loaded.model->to(device);
            loaded.model->eval();
            loaded.network = loaded.model.ptr();
            return loaded;
          }};
}

const PolicyLoader& find_policy_loader(const nlohmann::json& model, const std::string& where) {
  // The actor-critic loader reads any model entry, so it is asked last.
  static const std::vector<PolicyLoader> loaders = {networked_policy_loader(), group_actor_critic_loader()};
  for (const auto& l : loaders) {
    if (l.accepts(model)) return l;
  }
  throw InputError(where + ": no loader reads this model entry");
}

}  // namespace covey::policy
