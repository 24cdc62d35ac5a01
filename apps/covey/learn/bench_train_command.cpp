// `covey bench train --config FILE [--set k=v ...] [--targets -18.9,-12.0] [--max-env-steps N]`:
// the whole training loop's speed and its time to reach greedy-evaluation targets.
//
// Trains in a temporary run directory with evaluation every train.eval_every env-steps (default
// here 100k, 200 episodes) and stops once the last target is reached or the budget is spent.
// Reports env-steps/s of training (collection and updates; evaluation excluded), the gradient
// updates made and their rate (optimiser steps on the learning networks), and, per target,
// the training wall-clock seconds and env-steps at the first evaluation reaching it. For the
// algorithms that measure their parts (the PPO family: collection's acting, env stepping and
// storing; the update's values and advantages, minibatch forwards, backward passes, gradient
// clipping, optimiser steps and statistics), where the training seconds went.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"

namespace covey::cli {

namespace {

struct BenchTrainOptions {
  std::string config;
  std::vector<std::string> set;
  std::vector<double> targets = {-18.9, -12.0};
  bool keep = false;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

void run(const BenchTrainOptions& o) {
  if (o.targets.empty()) throw InputError("--targets needs at least one return");
  std::vector<std::string> set = {"train.eval_every=100000", "train.eval_episodes=200", "train.final_eval_episodes=0"};
  double last_target = o.targets[0];
  for (double t : o.targets) last_target = std::max(last_target, t);
  char stop[64];
  std::snprintf(stop, sizeof stop, "train.stop_at_return=%.17g", last_target);
  set.push_back(stop);
  set.insert(set.end(), o.set.begin(), o.set.end());  // the user's overrides win
  const config::RunConfig config = config::load_run_config(o.config, set);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("covey-bench-train-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  train::TrainOptions options;
  options.run_dir = dir.string();
  Profile profile;
  options.profile = &profile;
  const train::TrainSummary summary = run_training(config, options);

  std::ifstream in((dir / "metrics.csv").string());
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<size_t> eval_columns;
  size_t steps_col = 0, wall_col = 0;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "env_steps") steps_col = i;
    if (header[i] == "wall_s") wall_col = i;
    if (header[i].rfind("eval_return/", 0) == 0 &&
        config.group_policy.at(header[i].substr(std::string("eval_return/").size())) == "learn") {
      eval_columns.push_back(i);
    }
  }
  // One struct per target, not two vectors of doubles: GCC 12 reports a free-nonheap-object false
  // positive on those here once inlined into the unity build.
  struct Reached {
    double seconds = NAN, steps = NAN;
  };
  std::vector<Reached> reached(o.targets.size());
  while (std::getline(in, line)) {
    const auto row = split(line);
    if (row.size() != header.size() || row[eval_columns[0]].empty()) continue;
    double team = 0;
    for (size_t c : eval_columns) team += std::stod(row[c]);
    team /= static_cast<double>(eval_columns.size());
    for (size_t t = 0; t < o.targets.size(); ++t) {
      if (std::isnan(reached[t].seconds) && team >= o.targets[t]) {
        reached[t].seconds = std::stod(row[wall_col]);
        reached[t].steps = std::stod(row[steps_col]);
      }
    }
  }
  std::printf("bench train: %s (%s on %s, %lld envs, %lld env threads)\n", o.config.c_str(), config.algo.c_str(),
              config.env_name.c_str(), static_cast<long long>(config.env.get_int("num_envs")),
              static_cast<long long>(config.env.get_int("threads")));
  std::printf("  training: %lld env-steps in %.1f s = %.0f env-steps/s (evaluation %.1f s, not counted)\n",
              static_cast<long long>(summary.env_steps), summary.train_seconds,
              summary.train_seconds > 0 ? summary.env_steps / summary.train_seconds : 0.0, summary.eval_seconds);
  std::printf("  gradient updates: %lld = %.1f per second of training\n", static_cast<long long>(summary.gradient_updates),
              summary.train_seconds > 0 ? summary.gradient_updates / summary.train_seconds : 0.0);
  for (size_t t = 0; t < o.targets.size(); ++t) {
    if (std::isnan(reached[t].seconds)) {
      std::printf("  target %.2f: not reached in %lld env-steps\n", o.targets[t], static_cast<long long>(summary.env_steps));
    } else {
      std::printf("  target %.2f: reached after %.1f s of training (%.0f env-steps)\n", o.targets[t],
                  reached[t].seconds, reached[t].steps);
    }
  }
  if (!profile.parts().empty()) {
    std::printf("  where training's %.1f s went (parts as the algorithm measures them):\n", summary.train_seconds);
    double measured = 0;
    for (const auto& part : profile.parts()) {
      measured += part.seconds;
      std::printf("    %-32s %8.2f s  %5.1f%%  %9lld calls  %9.3f ms a call\n", part.name.c_str(), part.seconds,
                  100 * part.seconds / summary.train_seconds, static_cast<long long>(part.calls),
                  1000 * part.seconds / static_cast<double>(part.calls));
    }
    if (config.train.get_int("learner_threads") > 1) {
      // Parts then run on two threads at once, each thread's time counted: no remainder to print.
      std::printf("    (learner_threads = %lld: the update's parts add each thread's time, so they can add past 100%%)\n",
                  static_cast<long long>(config.train.get_int("learner_threads")));
    } else {
      std::printf("    %-32s %8.2f s  %5.1f%%\n", "the rest", summary.train_seconds - measured,
                  100 * (summary.train_seconds - measured) / summary.train_seconds);
    }
  }
  if (o.keep) {
    std::printf("  run kept in %s\n", dir.c_str());
  } else {
    std::filesystem::remove_all(dir);
  }
}

}  // namespace

void add_bench_train_command(CLI::App& bench) {
  const auto [command, options] = add_command<BenchTrainOptions>(
      bench, "train",
      "time the training loop (env-steps/s) and the training seconds until greedy evaluation reaches targets", run);
  command->add_option("--config", options->config, "the run's TOML configuration")->required();
  command->add_option("--set", options->set, "override a config key: section.key=value (repeatable)");
  command->add_option("--targets", options->targets, "greedy-evaluation returns to time (team mean over learning groups)")
      ->delimiter(',')->capture_default_str();
  command->add_flag("--keep", options->keep, "keep the temporary run directory");
}

}  // namespace covey::cli
