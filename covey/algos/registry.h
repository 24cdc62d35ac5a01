// The algorithm registry: every name `algo = "..."` accepts, the config keys it reads (its
// [algo_params] and [model] ParamDefs, generated from the family's ParamTable, with the reference
// defaults and their sources), the keys an earlier covey named or read otherwise, and how to build
// it for a training run. (How a checkpoint's group acts again is the policy layer's:
// covey/policy/loader.h.)
//
// A config key the chosen algorithm does not read is an error (covey/config/run_config.h), so params
// and model_params list exactly what the algorithm's code reads. Every entry's schema is
// registered with the config layer when this library loads, so configs validate against it. renamed and removed describe the
// run directories an earlier covey wrote (their config.toml lists every key it resolved), so that
// `covey train --resume` continues such a run with the values it had.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/algos/training_algorithm.h"
#include "covey/config/algorithm_schema.h"
#include "covey/core/params.h"

namespace covey::algos {

// The config schema (config::AlgorithmSchema: name, summary, the keys it reads, renamed and
// removed keys) and how to build the algorithm for a training run.
struct AlgorithmEntry : config::AlgorithmSchema {
  std::function<std::unique_ptr<algos::TrainingAlgorithm>(const algos::TrainingSetup&)> make;
};

// Sorted by name.
const std::vector<AlgorithmEntry>& algorithm_registry();
const AlgorithmEntry& find_algorithm(const std::string& name);  // InputError listing the valid ones

}  // namespace covey::algos
