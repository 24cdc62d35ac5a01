#include "covey/env/recorded_actions.h"

#include <cfloat>
#include <cmath>
#include <string>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey {
namespace {

std::string agent_list(const EnvSpec& spec) {
  std::string out;
  for (const auto& a : spec.agent_names()) out += (out.empty() ? "" : ", ") + a;
  return out;
}

// Reads one agent's action at `path` into `into` (Discrete: one int32; Box: action_size floats).
// Range and finiteness are left to check_*_actions; here only types, lengths and float32 overflow.
void parse_agent_action(const AgentGroup& group, const nlohmann::json& value, const std::string& path,
                        int32_t* discrete, float* box) {
  if (group.action_space.is_discrete()) {
    if (!value.is_number_integer()) {
      throw InputError(path + " must be an integer action in " + group.action_space.to_string() + ", got " +
                       value.dump());
    }
    // Out of int32 range is out of the space: report it here, before narrowing would wrap it.
    const bool negative = value.is_number_unsigned() ? false : value.get<int64_t>() < 0;
    if (negative || (value.is_number_unsigned() ? value.get<uint64_t>() >= static_cast<uint64_t>(group.action_space.n())
                                                : value.get<int64_t>() >= group.action_space.n())) {
      throw InputError(path + " is " + value.dump() + ", outside " + group.action_space.to_string());
    }
    *discrete = static_cast<int32_t>(value.get<int64_t>());
    return;
  }
  const int64_t size = group.action_size();
  if (!value.is_array() || static_cast<int64_t>(value.size()) != size) {
    throw InputError(path + " must be an array of " + std::to_string(size) + " numbers for " +
                     group.action_space.to_string() + ", got " + value.dump());
  }
  for (int64_t k = 0; k < size; ++k) {
    const nlohmann::json& x = value[k];
    const std::string at = path + "[" + std::to_string(k) + "]";
    if (!x.is_number()) throw InputError(at + " must be a number, got " + x.dump());
    const double v = x.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > FLT_MAX) {
      throw InputError(at + " is " + x.dump() + ", not a finite float32");
    }
    box[k] = static_cast<float>(v);
  }
}

}  // namespace

std::vector<EnvActions> parse_recorded_actions(const nlohmann::json& file, const EnvSpec& spec, int64_t steps_left) {
  if (!file.is_object()) throw InputError("must be a JSON object with \"steps\", got " + file.dump().substr(0, 60));
  const nlohmann::json& steps = json_array(json_field(file, "steps", ""), "steps");
  if (static_cast<int64_t>(steps.size()) > steps_left) {
    throw InputError("steps has " + std::to_string(steps.size()) + " entries but the episode allows only " +
                     std::to_string(steps_left) + " more (episode limit " + std::to_string(spec.episode_limit) +
                     " minus the state's t); steps[" + std::to_string(steps_left) + "] is one too many");
  }
  std::vector<EnvActions> out;
  const size_t groups = spec.groups.size();
  for (size_t s = 0; s < steps.size(); ++s) {
    const std::string path = "steps[" + std::to_string(s) + "]";
    const nlohmann::json& step = steps[s];
    if (step.is_array()) {
      if (static_cast<int64_t>(step.size()) != spec.num_agents()) {
        throw InputError(path + " has " + std::to_string(step.size()) + " actions; it needs one per agent (" +
                         std::to_string(spec.num_agents()) + ": " + agent_list(spec) + ")");
      }
    } else if (step.is_object()) {
      for (const auto& [agent, value] : step.items()) {
        if (spec.group_of(agent) < 0) {
          throw InputError(path + " names unknown agent '" + agent + "'; agents: " + agent_list(spec));
        }
      }
    } else {
      throw InputError(path + " must be an object of agent actions or an array of them in agent order, got " +
                       step.dump());
    }
    EnvActions& actions = out.emplace_back(spec);
    size_t position = 0;  // the agent's index in global agent order
    for (size_t g = 0; g < groups; ++g) {
      const AgentGroup& group = spec.groups[g];
      auto& discrete = actions.discrete[g];
      auto& box = actions.box[g];
      for (int64_t i = 0; i < group.num_agents(); ++i, ++position) {
        const std::string& agent = group.agents[i];
        const nlohmann::json* value = nullptr;
        std::string at;
        if (step.is_array()) {
          value = &step[position];
          at = path + "[" + std::to_string(position) + "] (" + agent + ")";
        } else {
          auto it = step.find(agent);
          if (it == step.end()) throw InputError(path + " has no action for agent " + agent);
          value = &*it;
          at = path + "." + agent;
        }
        parse_agent_action(group, *value, at, discrete.empty() ? nullptr : &discrete[i],
                           box.empty() ? nullptr : &box[i * group.action_size()]);
      }
    }
  }
  return out;
}

}  // namespace covey
