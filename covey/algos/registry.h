// The algorithm registry: every name `algo = "..."` accepts, its hyperparameters (ParamDefs with
// the reference defaults and their sources) and how to build it for a training run; and the policy
// loaders, one per algorithm family, that turn a checkpoint's group back into an actor (so the
// deployment Policy names no algorithm).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/algos/policy_loader.h"
#include "covey/algos/training_algorithm.h"
#include "covey/core/params.h"

namespace covey::algos {

struct AlgorithmEntry {
  std::string name;
  std::string summary;
  bool centralised_critic;
  std::vector<ParamDef> params;
  std::function<std::unique_ptr<algos::TrainingAlgorithm>(const algos::TrainingSetup&)> make;
};

// Sorted by name.
const std::vector<AlgorithmEntry>& algorithm_registry();
const AlgorithmEntry& find_algorithm(const std::string& name);  // InputError listing the valid ones

// The loader whose accepts() takes `model`; InputError naming `where` when none does.
const PolicyLoader& find_policy_loader(const nlohmann::json& model, const std::string& where);

}  // namespace covey::algos
