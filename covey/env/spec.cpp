#include "covey/env/spec.h"

namespace covey {

int64_t EnvSpec::num_agents() const {
  int64_t n = 0;
  for (const auto& g : groups) n += g.num_agents();
  return n;
}

std::vector<std::string> EnvSpec::agent_names() const {
  std::vector<std::string> names;
  for (const auto& g : groups) names.insert(names.end(), g.agents.begin(), g.agents.end());
  return names;
}

int EnvSpec::group_of(const std::string& agent, int64_t* index_in_group) const {
  for (size_t g = 0; g < groups.size(); ++g) {
    for (size_t i = 0; i < groups[g].agents.size(); ++i) {
      if (groups[g].agents[i] == agent) {
        if (index_in_group) *index_in_group = static_cast<int64_t>(i);
        return static_cast<int>(g);
      }
    }
  }
  return -1;
}

int EnvSpec::metric_index(const std::string& metric) const {
  for (size_t i = 0; i < metrics.size(); ++i) {
    if (metrics[i].name == metric) return static_cast<int>(i);
  }
  return -1;
}

bool same_agent_interface(const EnvSpec& a, const EnvSpec& b) {
  if (a.groups.size() != b.groups.size()) return false;
  for (size_t g = 0; g < a.groups.size(); ++g) {
    if (a.groups[g].obs_shape != b.groups[g].obs_shape || a.groups[g].agents != b.groups[g].agents ||
        a.groups[g].action_space.to_string() != b.groups[g].action_space.to_string()) {
      return false;
    }
  }
  return true;
}

}  // namespace covey
