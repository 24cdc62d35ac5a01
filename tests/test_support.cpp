#include "tests/test_support.h"

#include <algorithm>

#include "covey/env/actions.h"

namespace covey::testing {

std::vector<std::filesystem::path> recorded_files(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(data_path(dir))) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string mpe_env_name(const std::string& reference_env) {
  return "mpe/" + reference_env.substr(0, reference_env.rfind("_v"));
}

std::map<std::string, std::string> reference_params(const nlohmann::json& episode) {
  std::map<std::string, std::string> params;
  for (const auto& [key, value] : episode.at("env_kwargs").items()) {
    params[key] = value.is_boolean() ? (value.get<bool>() ? "true" : "false") : value.dump();
  }
  return params;
}

std::string underscored(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

nlohmann::json reference_start_state(const nlohmann::json& episode) {
  nlohmann::json state;
  state["entities"] = nlohmann::json::array();
  for (auto e : episode.at("initial_state")) {
    e["name"] = underscored(e.at("name").get<std::string>());
    state["entities"].push_back(e);
  }
  for (const char* hidden : {"goal", "goals", "key"}) {
    if (episode.contains(hidden)) state[hidden] = episode[hidden];
  }
  return state;
}

std::string episode_label(const std::filesystem::path& file, const nlohmann::json& episode) {
  return file.filename().string() + " " + episode.at("env").get<std::string>() + " seed " + episode.at("seed").dump() +
         (episode.at("continuous_actions").get<bool>() ? " continuous" : " discrete");
}

SingleEnv::SingleEnv(const std::string& name, const std::map<std::string, std::string>& params)
    : factory(name, params), env(factory.make()), outputs(env->spec()), actions(env->spec()) {}

void SingleEnv::step(const nlohmann::json& json_actions) {
  const EnvSpec& spec = env->spec();
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    for (int64_t i = 0; i < group.num_agents(); ++i) {
      const auto& a = json_actions.at(group.agents[i]);
      if (group.action_space.is_discrete()) {
        actions.discrete[g][i] = a.get<int32_t>();
      } else {
        for (int64_t k = 0; k < group.action_size(); ++k) {
          actions.box[g][i * group.action_size() + k] = a.at(k).get<float>();
        }
      }
    }
  }
  check_env_actions(spec, actions, outputs.slot, factory.strict_actions());
  env->step(actions.slot, outputs.slot);
}

std::vector<float> SingleEnv::obs(const std::string& agent) const {
  int64_t index = 0;
  const int g = env->spec().group_of(agent, &index);
  const int64_t size = env->spec().groups.at(g).obs_size();
  const float* begin = outputs.groups[g].obs.data() + index * size;
  return {begin, begin + size};
}

double SingleEnv::reward(const std::string& agent) const {
  int64_t index = 0;
  const int g = env->spec().group_of(agent, &index);
  return outputs.groups.at(g).reward[index];
}

bool SingleEnv::truncated(const std::string& agent) const {
  int64_t index = 0;
  const int g = env->spec().group_of(agent, &index);
  return outputs.groups.at(g).truncated[index];
}

bool SingleEnv::terminated(const std::string& agent) const {
  int64_t index = 0;
  const int g = env->spec().group_of(agent, &index);
  return outputs.groups.at(g).terminated[index];
}

}  // namespace covey::testing
