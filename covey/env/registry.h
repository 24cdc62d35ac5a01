// The env registry: every env by name ("mpe/simple_spread"), with its typed parameters, and the
// env wrappers every env can be made with.
//
// An EnvFactory resolves and validates parameters once (InputError for an unknown env, listing the
// valid names, or a bad parameter) and then makes any number of identical envs. Every env also
// accepts the framework parameters: strict_actions (reject out-of-bounds Box actions instead of
// clipping them), which the tools read from the factory, and the parameters of every registered
// wrapper (observation sharing over a channel registers its comm_* parameters this way).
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
// Nothing references these objects, so a program must keep the family's library although it uses
// none of its symbols (the build links every family that way: the covey_envs target). Registering a name twice is a programming error: std::logic_error
// while the program starts.
class EnvRegistrar {
 public:
  explicit EnvRegistrar(std::vector<EnvEntry> entries);
};

// All registered envs, sorted by name.
const std::vector<EnvEntry>& env_registry();
const EnvEntry& find_env(const std::string& name);

// A layer EnvFactory::make() may put around any env: its parameters, which every env accepts,
// and `wrap`, which returns the env wrapped as they ask, or the env itself when they ask for
// nothing (InputError, naming the parameter, when they do not fit the env). Wrappers apply in
// increasing `order`, innermost first: what changes one agent's own senses or actions comes
// before what agents exchange, so that a neighbour receives what the agent sensed.
struct EnvWrapperEntry {
  std::string name;  // "shared_observations"
  int order = 0;
  std::vector<ParamDef> params;
  std::function<std::unique_ptr<Env>(std::unique_ptr<Env>, const ParamValues&)> wrap;
};

// Registers a wrapper, as EnvRegistrar an env (a static object in the wrapper's own file). A name
// or a parameter registered twice is a std::logic_error while the program starts.
class EnvWrapperRegistrar {
 public:
  explicit EnvWrapperRegistrar(EnvWrapperEntry wrapper);
};

// Every registered wrapper, in the order make() applies them.
const std::vector<EnvWrapperEntry>& env_wrappers();
// The parameters every env accepts besides its own: strict_actions, then each wrapper's.
const std::vector<ParamDef>& framework_params();

class EnvFactory {
 public:
  EnvFactory(const std::string& name, const std::map<std::string, std::string>& params);
  // The env, inside every wrapper its parameters ask for.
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
