#include "covey/env/catalog.h"

#include "covey/env/scripted_policy.h"

namespace covey {

namespace {

nlohmann::ordered_json param_value_json(const ParamDef& def, double value) {
  switch (def.type) {
    case ParamDef::Type::kBool: return value != 0;
    case ParamDef::Type::kInt: return static_cast<int64_t>(value);
    case ParamDef::Type::kDouble: return value;
    case ParamDef::Type::kChoice: return def.format(value);
    case ParamDef::Type::kText: return def.default_text;
  }
  return value;
}

}  // namespace

std::vector<ParamDef> all_env_params(const EnvEntry& entry) {
  std::vector<ParamDef> params = entry.params;
  params.insert(params.end(), framework_params().begin(), framework_params().end());
  return params;
}

nlohmann::ordered_json space_json(const Space& space) {
  if (space.is_discrete()) return {{"type", "Discrete"}, {"n", space.n()}};
  return {{"type", "Box"}, {"low", space.low()}, {"high", space.high()}, {"shape", space.shape()}};
}

nlohmann::ordered_json env_catalog_json(const EnvEntry& entry, const EnvSpec& spec) {
  nlohmann::ordered_json out = {{"name", entry.name}, {"summary", entry.summary}};
  out["groups"] = nlohmann::ordered_json::array();
  for (const auto& g : spec.groups) {
    nlohmann::ordered_json group = {{"name", g.name},
                                    {"agents", g.agents},
                                    {"obs_shape", g.obs_shape},
                                    {"obs_scale", g.obs_scale},
                                    {"action_space", space_json(g.action_space)},
                                    {"has_action_mask", g.has_action_mask}};
    // Only a group with an entity set has the key (docs/architecture.md, Entity sets).
    if (g.has_entities()) {
      group["entities"] = {{"max_entities", g.entities.max_entities},
                           {"features", g.entities.features},
                           {"kinds", g.entities.kinds},
                           {"doc", g.entities.doc}};
    }
    group["policies"] = scripted_policy_names(spec.name, g.name);  // what [groups.<g>] policy may name
    out["groups"].push_back(std::move(group));
  }
  out["state_shape"] = spec.state_shape;
  out["episode_limit"] = spec.episode_limit;
  out["metrics"] = nlohmann::ordered_json::array();
  for (const auto& m : spec.metrics) out["metrics"].push_back({{"name", m.name}, {"doc", m.doc}});
  out["safety"] = {{"unsafe_metrics", spec.safety.unsafe_metrics}, {"doc", spec.safety.doc}};
  out["parameters"] = nlohmann::ordered_json::array();
  for (const auto& p : all_env_params(entry)) {
    nlohmann::ordered_json param = {
        {"name", p.name}, {"type", p.type_name()}, {"default", param_value_json(p, p.default_value)}, {"doc", p.doc}};
    // A choice's type already lists its words; only numbers have a range.
    if (p.type == ParamDef::Type::kInt || p.type == ParamDef::Type::kDouble) {
      param["min"] = param_value_json(p, p.min);
      param["max"] = param_value_json(p, p.max);
    }
    out["parameters"].push_back(std::move(param));
  }
  return out;
}

}  // namespace covey
