// The covey command line: one function per subcommand, each adding itself to the CLI11 app.
//
// A subcommand's callback does its work and returns normally on success. It throws InputError
// for bad input (main maps it to exit code 2, and CLI11 parse errors too) and anything else for
// a failure (exit code 1). Errors go to stderr, results to stdout.
#pragma once

#include <CLI/CLI.hpp>

namespace covey::cli {

void add_envs_command(CLI::App& app);
void add_rollout_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_bench_command(CLI::App& app);

#ifdef COVEY_WITH_TORCH
// The learning commands (apps/covey/learn/), built with LibTorch.
void add_train_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_algos_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_robustness_command(CLI::App& app);
void add_bench_train_command(CLI::App& bench);
#endif

}  // namespace covey::cli
