// `covey train CONFIG.toml [--set section.key=value ...] [--run-dir DIR]` and
// `covey train --resume RUN_DIR [--set train.key=value ...]`: trains (covey/train/trainer.h),
// then prints the run directory and the final evaluation.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"

namespace covey::cli {

namespace {

struct TrainCommandOptions {
  std::string config;
  std::vector<std::string> set;
  std::string run_dir;
  std::string resume;
  bool quiet = false;
};

void run(const TrainCommandOptions& o) {
  if (o.config.empty() == o.resume.empty()) {
    throw InputError("give either CONFIG (a new run) or --resume RUN_DIR (continue one), not both or neither");
  }
  if (!o.resume.empty() && !o.run_dir.empty()) throw InputError("--run-dir cannot be combined with --resume");
  config::RunConfig config = o.resume.empty() ? config::load_run_config(o.config, o.set)
                                             : train::load_resume_config(o.resume, o.set);
  train::TrainOptions options;
  options.run_dir = o.resume.empty() ? o.run_dir : o.resume;
  options.resume = !o.resume.empty();
  if (!o.quiet) {
    options.progress = &std::cerr;
    options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  }
  const train::TrainSummary summary = run_training(config, options);
  std::printf("run: %s\n", summary.run_dir.c_str());
  std::printf("env steps: %lld (stopped: %s), training %.1f s, evaluation %.1f s\n",
              static_cast<long long>(summary.env_steps), train::stop_reason_name(summary.stop_reason), summary.train_seconds,
              summary.eval_seconds);
  if (!summary.final_eval.is_null()) {
    if (summary.final_eval.contains("selected_by")) {
      const auto& by = summary.final_eval["selected_by"];
      std::printf("policy: checkpoints/best (env step %lld), chosen by its validation %s %.4f; the last "
                  "policy's evaluation is in eval_last.json\n",
                  summary.final_eval["env_steps"].get<long long>(), by["select_metric"].get<std::string>().c_str(),
                  by["validation_score"].get<double>());
    }
    print_eval_summary(summary.final_eval);
    std::printf("evaluation saved in %s/eval.json\n", summary.run_dir.c_str());
  }
}

}  // namespace

void add_train_command(CLI::App& app) {
  const auto [command, options] = add_command<TrainCommandOptions>(
      app, "train",
      "train agents from a TOML config; writes runs/<name>-<time>/ (config.toml, metrics.csv, checkpoints/, "
      "eval.json)",
      run);
  command->add_option("config", options->config, "the run's TOML configuration (see configs/)");
  command->add_option("--set", options->set, "override a config key: section.key=value (repeatable)");
  command->add_option("--run-dir", options->run_dir, "write the run here instead of runs/<name>-<time>/");
  command->add_option("--resume", options->resume, "continue the run in this directory from its newest checkpoint");
  command->add_flag("--quiet", options->quiet, "no progress output");
}

}  // namespace covey::cli
