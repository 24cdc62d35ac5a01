// `covey envs [--env NAME] [--param k=v ...] [--json]`: what every registered env offers.
//
// For each env: its groups (agents, observation shape, action space), global state shape, episode
// limit, episode metrics and parameters (type, default, range, doc). Shapes follow from the
// parameters, so `--param` shows the spec an env has with those values (it needs `--env`).
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/env/catalog.h"
#include "covey/env/scripted_policy.h"

namespace covey::cli {

namespace {

struct EnvsOptions {
  EnvOptions env;
  bool json = false;
};

void print_env(const EnvEntry& entry, const EnvSpec& spec) {
  std::printf("%s: %s\n", entry.name.c_str(), entry.summary.c_str());
  std::printf("  groups:\n");
  for (const auto& g : spec.groups) {
    std::string agents;
    for (const auto& a : g.agents) agents += (agents.empty() ? "" : " ") + a;
    std::printf("    %-14s x%-3lld obs %-8s action %s%s\n      agents: %s\n", g.name.c_str(),
                static_cast<long long>(g.num_agents()), shape_to_string(g.obs_shape).c_str(),
                g.action_space.to_string().c_str(), g.has_action_mask ? " (with legal-action mask)" : "",
                agents.c_str());
    if (g.has_entities()) {
      std::string features, kinds;
      for (const auto& f : g.entities.features) features += (features.empty() ? "" : " ") + f;
      for (const auto& k : g.entities.kinds) kinds += (kinds.empty() ? "" : " ") + k;
      std::printf("      entities: up to %lld per agent, features %s; kinds %s\n",
                  static_cast<long long>(g.entities.max_entities), features.c_str(), kinds.c_str());
    }
    std::string policies;
    for (const auto& n : scripted_policy_names(spec.name, g.name)) policies += (policies.empty() ? "" : " ") + n;
    std::printf("      scripted policies: %s\n", policies.c_str());
  }
  std::printf("  state %s, episode limit %lld steps\n", shape_to_string(spec.state_shape).c_str(),
              static_cast<long long>(spec.episode_limit));
  std::printf("  metrics:\n");
  if (spec.metrics.empty()) std::printf("    (none)\n");
  for (const auto& m : spec.metrics) std::printf("    %-20s %s\n", m.name.c_str(), m.doc.c_str());
  std::printf("  parameters:\n");
  for (const auto& p : all_env_params(entry)) {
    const bool numeric = p.type == ParamDef::Type::kInt || p.type == ParamDef::Type::kDouble;
    const std::string range = numeric ? "[" + p.format(p.min) + ", " + p.format(p.max) + "]" : "";
    std::printf("    %-20s %-5s default %-7s %-14s %s\n", p.name.c_str(), p.type_name().c_str(),
                p.default_string().c_str(), range.c_str(), p.doc.c_str());
  }
}

void run(const EnvsOptions& options) {
  if (!options.env.params.empty() && options.env.env.empty()) {
    throw InputError("--param needs --env: parameters belong to one env");
  }
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  bool first = true;
  for (const EnvEntry& entry : env_registry()) {
    if (!options.env.env.empty() && entry.name != options.env.env) continue;
    EnvOptions env_options = options.env;
    env_options.env = entry.name;
    const EnvFactory factory = make_factory(env_options);
    if (options.json) {
      all.push_back(env_catalog_json(entry, factory.spec()));
    } else {
      if (!first) std::printf("\n");
      print_env(entry, factory.spec());
    }
    first = false;
  }
  if (first) find_env(options.env.env);  // throws, listing the valid names
  if (options.json) std::cout << nlohmann::ordered_json{{"envs", all}}.dump(2) << "\n";
}

}  // namespace

void add_envs_command(CLI::App& app) {
  const auto [command, options] = add_command<EnvsOptions>(
      app, "envs", "list every registered env: groups, spaces, state, episode limit, metrics and parameters", run);
  add_env_options(command, options->env, /*required=*/false);
  command->add_flag("--json", options->json, "print JSON instead of text");
}

}  // namespace covey::cli
