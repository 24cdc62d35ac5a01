#include "covey/envs/mpe/mpe_env.h"

#include <sstream>

#include "covey/core/json_fields.h"

namespace covey::mpe {

std::vector<ParamDef> common_params() {
  return {
      ParamDef::integer("max_cycles", 25, 1, 1'000'000, "steps after which every agent is truncated"),
      ParamDef::boolean("continuous_actions", false, "Box actions instead of Discrete ones"),
      ParamDef::boolean("reference_seeding", false,
                        "reset(seed) draws from numpy's PCG64 as PettingZoo does, giving its start for that seed"),
  };
}

namespace {
std::string group_name(const std::string& agent) {
  const auto cut = agent.rfind('_');
  return cut == std::string::npos ? agent : agent.substr(0, cut);
}
}  // namespace

EnvSpec build_spec(const std::string& name, const World& world, bool continuous, int64_t max_cycles,
                   const std::vector<int>& obs_sizes, std::vector<MetricDef> metrics) {
  EnvSpec spec;
  spec.name = name;
  spec.episode_limit = max_cycles;
  spec.metrics = std::move(metrics);
  spec.position_dim = 2;
  int64_t state_size = 0;
  for (int i = 0; i < world.num_agents; ++i) {
    const std::string group = group_name(world.names[i]);
    const int dim = world.action_size(i, continuous);
    Space space = continuous ? Space::box(0.0f, 1.0f, {dim}) : Space::discrete(dim);
    if (spec.groups.empty() || spec.groups.back().name != group) {
      for (const auto& g : spec.groups) {
        if (g.name == group) throw std::logic_error("MPE agents of group " + group + " are not contiguous");
      }
      AgentGroup g;
      g.name = group;
      g.obs_shape = {obs_sizes[i]};
      g.action_space = space;
      spec.groups.push_back(std::move(g));
    }
    AgentGroup& g = spec.groups.back();
    if (g.obs_shape[0] != obs_sizes[i] || !(g.action_space == space)) {
      throw std::logic_error("MPE agent " + world.names[i] + " differs from its group " + group);
    }
    g.agents.push_back(world.names[i]);
    state_size += obs_sizes[i];
  }
  // MPE's world is in its own units throughout (positions about [-1, 1], speeds below 1.3,
  // communication one-hot or in [0, 1], colours in [0, 1]): 1 is every element's scale.
  for (AgentGroup& g : spec.groups) g.obs_scale.assign(static_cast<size_t>(g.obs_size()), 1.0f);
  spec.state_shape = {state_size};
  return spec;
}

void save_entities(const World& world, nlohmann::json& out) {
  nlohmann::json entities = nlohmann::json::array();
  for (int i = 0; i < world.num_entities(); ++i) {
    nlohmann::json e;
    e["name"] = world.names[i];
    e["p_pos"] = {world.px[i], world.py[i]};
    e["p_vel"] = {world.vx[i], world.vy[i]};
    if (i < world.num_agents) {
      const double* c = &world.c[static_cast<size_t>(i) * world.dim_c];
      e["c"] = std::vector<double>(c, c + world.dim_c);
    }
    entities.push_back(std::move(e));
  }
  out["entities"] = std::move(entities);
}

void load_entities(const nlohmann::json& state, World& world) {
  if (!state.is_object()) throw InputError("state must be a JSON object, got " + std::string(state.type_name()));
  const auto& entities = json_array(json_field(state, "entities", ""), "entities");
  if (entities.size() != static_cast<size_t>(world.num_entities())) {
    std::string names;
    for (const auto& n : world.names) names += " " + n;
    throw InputError("entities must list " + std::to_string(world.num_entities()) + " entities (" + names.substr(1) +
                     "), got " + std::to_string(entities.size()));
  }
  for (int i = 0; i < world.num_entities(); ++i) {
    const std::string path = "entities[" + std::to_string(i) + "]";
    const auto& e = entities[i];
    const std::string name = json_string(json_field(e, "name", path), path + ".name");
    if (name != world.names[i]) {
      throw InputError(path + ".name is '" + name + "', expected '" + world.names[i] + "' (reference entity order)");
    }
    const auto pos = json_numbers(json_field(e, "p_pos", path), path + ".p_pos", 2);
    const auto vel = json_numbers(json_field(e, "p_vel", path), path + ".p_vel", 2);
    world.px[i] = pos[0];
    world.py[i] = pos[1];
    world.vx[i] = vel[0];
    world.vy[i] = vel[1];
    if (i < world.num_agents) {
      double* c = &world.c[static_cast<size_t>(i) * world.dim_c];
      if (const auto* cj = json_optional_field(e, "c", path)) {
        const auto values = json_numbers(*cj, path + ".c", world.dim_c);
        for (int k = 0; k < world.dim_c; ++k) c[k] = values[k];
      } else {
        for (int k = 0; k < world.dim_c; ++k) c[k] = 0.0;
      }
    } else if (json_optional_field(e, "c", path)) {
      throw InputError(path + ".c is given, but " + name + " is a landmark and has no communication state");
    }
  }
}

void save_metrics(const EnvSpec& spec, const std::vector<double>& metrics, nlohmann::json& out) {
  nlohmann::json values = nlohmann::json::object();
  for (size_t m = 0; m < spec.metrics.size(); ++m) values[spec.metrics[m].name] = metrics[m];
  out["metrics"] = std::move(values);
}

std::vector<double> load_metrics(const EnvSpec& spec, const nlohmann::json& state) {
  std::vector<double> metrics(spec.metrics.size(), 0.0);
  const nlohmann::json* given = json_optional_field(state, "metrics", "");
  if (!given) return metrics;
  if (!given->is_object()) throw InputError("metrics must be an object of {name: number}, got " + given->dump());
  for (const auto& [name, value] : given->items()) {
    const int m = spec.metric_index(name);
    if (m < 0) {
      std::string valid;
      for (const auto& def : spec.metrics) valid += " " + def.name;
      throw InputError("metrics." + name + " is not a metric of " + spec.name + "; valid:" + valid);
    }
    metrics[m] = json_number(value, "metrics." + name);
  }
  return metrics;
}

int landmark_index(const World& world, const std::string& name, const std::string& field) {
  for (int i = world.num_agents; i < world.num_entities(); ++i) {
    if (world.names[i] == name) return i;
  }
  std::string valid;
  for (int i = world.num_agents; i < world.num_entities(); ++i) valid += " " + world.names[i];
  throw InputError(field + " is '" + name + "', not a landmark; valid:" + valid);
}

}  // namespace covey::mpe
