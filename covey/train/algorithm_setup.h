// How a RunConfig becomes the TrainingAlgorithm it names.
//
// learning_groups(): the spec's groups whose [groups.<group>] policy is "learn", in spec order.
// make_algorithm(): gives the algorithm registry (covey/algos/registry.h) what the config says
// about the learner (the spec, the learning groups, the [model] options, [algo_params], the
// device, the number of envs), each other group's scripted policy, the seed and the env threads.
// The factory must outlive the algorithm. InputError for a device torch does not know or this
// machine does not have.
#pragma once

#include <memory>
#include <vector>

#include "covey/algos/training_algorithm.h"
#include "covey/env/registry.h"
#include "covey/config/run_config.h"

namespace covey::train {

std::vector<int> learning_groups(const config::RunConfig& config, const EnvSpec& spec);

std::unique_ptr<algos::TrainingAlgorithm> make_algorithm(const config::RunConfig& config, const EnvFactory& factory);

}  // namespace covey::train
