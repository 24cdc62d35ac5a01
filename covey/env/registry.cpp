#include "covey/env/registry.h"

#include <algorithm>
#include <stdexcept>

#include "covey/comm/shared_observations.h"
#include "covey/core/error.h"

namespace covey {

namespace {
// Function-local, so that a registrar in another file may run before any static of this one is
// initialised; kept sorted by name as entries arrive.
std::vector<EnvEntry>& registered_envs() {
  static std::vector<EnvEntry> envs;
  return envs;
}
}  // namespace

EnvRegistrar::EnvRegistrar(std::vector<EnvEntry> entries) {
  std::vector<EnvEntry>& envs = registered_envs();
  for (EnvEntry& entry : entries) {
    const auto at = std::lower_bound(envs.begin(), envs.end(), entry.name,
                                     [](const EnvEntry& e, const std::string& name) { return e.name < name; });
    if (at != envs.end() && at->name == entry.name) throw std::logic_error("env " + entry.name + " is registered twice");
    envs.insert(at, std::move(entry));
  }
}

const std::vector<EnvEntry>& env_registry() { return registered_envs(); }

const std::vector<ParamDef>& framework_params() {
  static const std::vector<ParamDef> params = [] {
    std::vector<ParamDef> all = {
        ParamDef::boolean("strict_actions", false, "reject Box actions outside their bounds instead of clipping them"),
    };
    for (auto& p : comm::comm_params()) all.push_back(std::move(p));
    return all;
  }();
  return params;
}

const EnvEntry& find_env(const std::string& name) {
  const auto& all = env_registry();
  std::vector<std::string> names;
  for (const auto& e : all) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  std::string msg = "unknown env '" + name + "'";
  const std::string near = nearest_name(name, names);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  msg += "; valid envs:";
  for (const auto& n : names) msg += " " + n;
  throw InputError(msg);
}

EnvFactory::EnvFactory(const std::string& name, const std::map<std::string, std::string>& params)
    : entry_(&find_env(name)) {
  std::vector<ParamDef> defs = entry_->params;
  defs.insert(defs.end(), framework_params().begin(), framework_params().end());
  params_ = resolve_params("env " + name, defs, params);
  spec_ = make()->spec();
}

std::unique_ptr<Env> EnvFactory::make() const { return comm::with_shared_observations(entry_->make(params_), params_); }

}  // namespace covey
