#include "covey/env/actions.h"

#include <cmath>
#include <sstream>

#include "covey/core/error.h"

namespace covey {

namespace {

[[noreturn]] void reject(const AgentGroup& group, int64_t env, int64_t num_envs, int64_t agent,
                         const std::string& what) {
  std::ostringstream m;
  m << "action for agent " << group.agents[agent];
  if (num_envs > 1) m << " in env " << env;
  m << " " << what;
  throw InputError(m.str());
}

}  // namespace

void check_discrete_actions(const AgentGroup& group, const int32_t* actions, const uint8_t* masks,
                            int64_t num_envs) {
  const int64_t agents = group.num_agents();
  const int64_t total = num_envs * agents;
  const auto n = static_cast<uint32_t>(group.action_space.n());
  // Fast path: one branch-free pass; only a failing batch pays for locating the culprit.
  uint32_t bad = 0;
  for (int64_t i = 0; i < total; ++i) bad |= static_cast<uint32_t>(static_cast<uint32_t>(actions[i]) >= n);
  if (bad) {
    for (int64_t i = 0; i < total; ++i) {
      if (static_cast<uint32_t>(actions[i]) >= n) {
        reject(group, i / agents, num_envs, i % agents,
               "is " + std::to_string(actions[i]) + ", outside " + group.action_space.to_string());
      }
    }
  }
  if (masks) {
    for (int64_t i = 0; i < total; ++i) {
      if (!masks[i * n + actions[i]]) {
        reject(group, i / agents, num_envs, i % agents, "is " + std::to_string(actions[i]) + ", an illegal action");
      }
    }
  }
}

void check_box_actions(const AgentGroup& group, float* actions, int64_t num_envs, bool strict) {
  const int64_t agents = group.num_agents();
  const int64_t dim = group.action_size();
  const float* low = group.action_space.low().data();
  const float* high = group.action_space.high().data();
  for (int64_t e = 0; e < num_envs; ++e) {
    for (int64_t a = 0; a < agents; ++a) {
      float* x = actions + (e * agents + a) * dim;
      for (int64_t d = 0; d < dim; ++d) {
        const float v = x[d];
        if (!std::isfinite(v) || (strict && (v < low[d] || v > high[d]))) {
          std::ostringstream m;
          m << "element " << d << " is " << v;
          if (std::isfinite(v)) m << ", outside [" << low[d] << ", " << high[d] << "] (strict_actions)";
          reject(group, e, num_envs, a, m.str());
        }
        x[d] = v < low[d] ? low[d] : (v > high[d] ? high[d] : v);
      }
    }
  }
}

void check_env_actions(const EnvSpec& spec, EnvActions& actions, const OutputSlot& current, bool strict) {
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    if (group.action_space.is_discrete()) {
      check_discrete_actions(group, actions.discrete[g].data(), current.groups[g].action_mask, 1);
    } else {
      check_box_actions(group, actions.box[g].data(), 1, strict);
    }
  }
}

}  // namespace covey
