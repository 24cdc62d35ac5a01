// The algorithm registry: every name `algo = "..."` accepts, its hyperparameters (ParamDefs with
// the reference defaults and their sources) and how to build it for a training run.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "covey/core/params.h"
#include "covey/train/algorithm.h"

namespace covey::algos {

struct AlgorithmEntry {
  std::string name;
  std::string summary;
  bool centralised_critic;
  std::vector<ParamDef> params;
  std::function<std::unique_ptr<train::TrainingAlgorithm>(const train::TrainingSetup&)> make;
};

// Sorted by name.
const std::vector<AlgorithmEntry>& algorithm_registry();
const AlgorithmEntry& find_algorithm(const std::string& name);  // InputError listing the valid ones

}  // namespace covey::algos
