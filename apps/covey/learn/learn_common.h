// Shared by the learning commands: training a run as the program does, and printing an
// evaluation report.
#pragma once

#include <nlohmann/json.hpp>

#include "covey/train/trainer.h"

namespace covey::cli {

// train::train() with LibTorch's threads set to the run's train.torch_threads first: a
// process-wide setting, so the program makes it, not the library.
train::TrainSummary run_training(const config::RunConfig& config, const train::TrainOptions& options);

// One line per group ("agent: return -10.21 +- 0.12 (95% CI [-10.33, -10.09]) over 1000 episodes")
// and per metric.
void print_eval_summary(const nlohmann::ordered_json& report);

}  // namespace covey::cli
