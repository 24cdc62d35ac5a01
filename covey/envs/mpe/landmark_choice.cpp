#include "covey/envs/mpe/landmark_choice.h"

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/envs/mpe/mpe_env.h"

namespace covey::mpe {

std::string landmark_names(const World& world) {
  std::string names;
  for (int i = world.num_agents; i < world.num_entities(); ++i) names += (names.empty() ? "" : " ") + world.names[i];
  return names;
}

int load_landmark_choice(const nlohmann::json& object, const std::string& key, const std::string& path,
                         const World& world) {
  const auto it = object.is_object() ? object.find(key) : object.end();
  if (it == object.end() || !it->is_string()) {
    const std::string problem = it == object.end() ? "is missing" : "must be a landmark name, got " + it->dump();
    throw InputError(path + " " + problem + "; valid: " + landmark_names(world));
  }
  return landmark_index(world, it->get<std::string>(), path);
}

}  // namespace covey::mpe
