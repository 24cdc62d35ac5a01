// Options shared by every subcommand that takes an env: `--env NAME` and repeatable
// `--param key=value`.
//
// add_env_options() declares both on a subcommand and collects them into an EnvOptions the caller
// owns (it must outlive parsing). make_factory() turns the collected options into an EnvFactory:
// it throws InputError for a malformed or repeated assignment, an unknown env (listing the valid
// ones) or an unknown or out-of-range parameter (listing the valid ones).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "covey/env/registry.h"

namespace covey::cli {

struct EnvOptions {
  std::string env;                  // registry name, e.g. "mpe/simple_spread"
  std::vector<std::string> params;  // "key=value" strings as given, in order
};

// `required` makes --env mandatory (replay, rollout, bench); `covey envs` takes it as a filter.
void add_env_options(CLI::App* command, EnvOptions& options, bool required = true);

EnvFactory make_factory(const EnvOptions& options);

// For --seed options: seeds are integers in [0, 2^64); CLI11 alone would wrap "-1" around.
CLI::Validator non_negative_seed();

// "2000:2500:10" (first, end exclusive, step, as Python's range) or "3,7,11": the reset seed of
// each episode in turn.
std::vector<uint64_t> parse_episode_seeds(const std::string& text);

}  // namespace covey::cli
