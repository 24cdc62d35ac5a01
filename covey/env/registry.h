// The env registry: every env by name ("mpe/simple_spread"), with its typed parameters.
//
// An EnvFactory resolves and validates parameters once (InputError for an unknown env, listing the
// valid names, or a bad parameter) and then makes any number of identical envs. Every env also
// accepts the framework parameters: strict_actions (reject out-of-bounds Box actions instead of
// clipping them), which the tools read from the factory, and the comm_* parameters of
// covey/comm/shared_observations.h, which share observations over a noisy, delayed, lossy channel.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "covey/core/params.h"
#include "covey/env/env.h"

namespace covey {

struct EnvEntry {
  std::string name;
  std::string summary;  // one line
  std::vector<ParamDef> params;
  std::function<std::unique_ptr<Env>(const ParamValues&)> make;
};

// Adds a family's envs to the registry. Each family defines one at namespace scope in its own
// source file (`const EnvRegistrar registered({...});`), so adding a family edits no central list.
// Nothing references these objects, so the library that holds them must be linked whole (a plain
// static link drops them). Registering a name twice is a programming error: std::logic_error
// while the program starts.
class EnvRegistrar {
 public:
  explicit EnvRegistrar(std::vector<EnvEntry> entries);
};

// All registered envs, sorted by name.
const std::vector<EnvEntry>& env_registry();
const EnvEntry& find_env(const std::string& name);
// The parameters every env accepts besides its own.
const std::vector<ParamDef>& framework_params();

class EnvFactory {
 public:
  EnvFactory(const std::string& name, const std::map<std::string, std::string>& params);
  // The env, wrapped for observation sharing when the comm_* parameters ask for it.
  std::unique_ptr<Env> make() const;
  const EnvSpec& spec() const { return spec_; }
  const ParamValues& params() const { return params_; }
  bool strict_actions() const { return params_.get_bool("strict_actions"); }

 private:
  const EnvEntry* entry_;
  ParamValues params_;
  EnvSpec spec_;
};

}  // namespace covey
