// The set-up every subcommand shares: how it is added, the env it takes (`--env NAME` and
// repeatable `--param key=value`), and the checks on its counts, threads and seeds.
//
// add_command() adds a subcommand whose options struct lives as long as the app (CLI11 writes
// into it while parsing) and is handed to `run` when the subcommand is chosen. add_env_options()
// declares --env and --param on a subcommand and collects them into an EnvOptions. make_factory()
// turns those into an EnvFactory; it throws InputError for a malformed or repeated assignment, an
// unknown env (listing the valid ones) or an unknown or out-of-range parameter (listing the valid
// ones). The checks throw InputError naming the option, which main turns into exit code 2.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "covey/env/registry.h"

namespace covey::cli {

template <class Options>
std::pair<CLI::App*, Options*> add_command(CLI::App& parent, const std::string& name, const std::string& description,
                                           void (*run)(const Options&)) {
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(name, description);
  command->callback([options, run] { run(*options); });
  return {command, options.get()};
}

struct EnvOptions {
  std::string env;                  // registry name, e.g. "mpe/simple_spread"
  std::vector<std::string> params;  // "key=value" strings as given, in order
};

// `required` makes --env mandatory (replay, rollout, bench); `covey envs` takes it as a filter.
void add_env_options(CLI::App* command, EnvOptions& options, bool required = true);

EnvFactory make_factory(const EnvOptions& options);

// A repeatable --param KEY=VALUE option, and what its assignments say (InputError for a malformed
// or repeated one). `covey eval` takes them as overrides of a trained run's parameters.
void add_param_option(CLI::App* command, std::vector<std::string>& params, const std::string& description);
std::map<std::string, std::string> parse_params(const std::vector<std::string>& params);

// "--episodes must be at least 1, got 0".
void require_at_least(const std::string& option, int64_t value, int64_t least);
// More threads than this is a typo, not a machine.
inline constexpr int kMaxThreads = 1024;
// "--threads must be in [1, 1024], got 0".
void require_threads(const std::string& option, int64_t threads);

// For --seed options: seeds are integers in [0, 2^64); CLI11 alone would wrap "-1" around.
CLI::Validator non_negative_seed();

// --action K (rollout, render): every group Discrete with more than K actions, else an InputError
// naming the first that is not.
void require_constant_action(const EnvSpec& spec, int64_t action);

// "2000:2500:10" (first, end exclusive, step, as Python's range) or "3,7,11": the reset seed of
// each episode in turn.
std::vector<uint64_t> parse_episode_seeds(const std::string& text);

}  // namespace covey::cli
