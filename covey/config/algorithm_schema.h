// What the config layer knows of an algorithm without building one: its name, the keys it reads
// in [algo_params] and [model] (ParamDefs with defaults, ranges and sources), and the keys an
// earlier covey wrote otherwise. The config parser (run_config.h) validates a config against the
// schema of the algorithm it names, so configs are read and checked without LibTorch.
//
// The layer that implements the algorithms registers their schemas when its library loads
// (covey/algos/registry.cpp, with an AlgorithmSchemaRegistrar); a program that links no
// algorithm (a config fuzzer, say) may register schemas of its own.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "covey/core/params.h"

namespace covey::config {

// A key an earlier covey wrote under another name or section, both "section.key"
// ("algo_params.update_epochs" -> "algo_params.epochs").
struct RenamedKey {
  std::string from, to;
};

// A key an earlier covey wrote that this one no longer has; `off` is the value (as config.toml
// wrote it) under which it changed nothing, the only one a resumed run can continue with.
struct RemovedKey {
  std::string key, off;
};

struct AlgorithmSchema {
  std::string name;
  std::string summary;
  // The family whose learner trains it: "on-policy", "value-based", "actor-critic on replay" (the
  // MADDPG family), "networked". A run's learning groups may name other algorithms
  // ([groups.<g>] algo) of the run's family where per_group (its learner trains each group with
  // its own algorithm and [groups.<g>.algo_params]), and the two off-policy families may sit
  // side by side (the value-based groups with one algorithm and one [algo_params]); an on-policy
  // group beside an off-policy one is refused.
  std::string family;
  bool per_group = false;
  std::vector<ParamDef> params;        // [algo_params]
  std::vector<ParamDef> model_params;  // [model]: the network keys this family reads
  std::vector<RenamedKey> renamed;
  std::vector<RemovedKey> removed;
};

// Registers the schemas `make` returns when constructed (at static initialisation); a name
// registered twice is a std::logic_error.
struct AlgorithmSchemaRegistrar {
  explicit AlgorithmSchemaRegistrar(const std::function<std::vector<AlgorithmSchema>()>& make);
};

// Every registered schema, sorted by name.
const std::vector<AlgorithmSchema>& algorithm_schemas();
// InputError naming `name`, the nearest registered name and the valid ones when none matches.
const AlgorithmSchema& find_algorithm_schema(const std::string& name);

}  // namespace covey::config
