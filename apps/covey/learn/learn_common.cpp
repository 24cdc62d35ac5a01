#include "apps/covey/learn/learn_common.h"

#include <cstdio>

#include "covey/train/process_setup.h"

namespace covey::cli {

train::TrainSummary run_training(const config::RunConfig& config, const train::TrainOptions& options) {
  train::set_torch_threads(config.train.get_int("torch_threads"));
  return train::train(config, options);
}

void print_eval_summary(const nlohmann::ordered_json& report) {
  const long long episodes = report.value("episodes", 0LL);
  std::printf("evaluation (%s, %lld episodes, seed %llu):\n", report.value("stochastic", false) ? "stochastic" : "greedy",
              episodes, report.value("seed", 0ULL));
  for (const auto& [group, s] : report["groups"].items()) {
    std::printf("  %-16s return %10.4f  std %8.4f  95%% CI [%.4f, %.4f]\n", group.c_str(), s["return_mean"].get<double>(),
                s["return_std"].get<double>(), s["return_ci95"][0].get<double>(), s["return_ci95"][1].get<double>());
  }
  for (const auto& [metric, s] : report["metrics"].items()) {
    std::printf("  %-16s mean   %10.4f  std %8.4f  95%% CI [%.4f, %.4f]\n", metric.c_str(), s["mean"].get<double>(),
                s["std"].get<double>(), s["ci95"][0].get<double>(), s["ci95"][1].get<double>());
  }
}

}  // namespace covey::cli
