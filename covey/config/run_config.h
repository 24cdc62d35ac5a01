// RunConfig: a training run's whole configuration, read from a TOML file plus `--set` overrides
// and validated before any work starts.
//
// File layout (every key optional except env.name and algo; docs/config.md lists them all):
//   name = "mappo_simple_spread"   run name (the run directory is runs/<name>-<UTC time>)
//   seed = 0                       fixes the run: envs, initial weights, sampling
//   algo = "mappo"                 a registered algorithm (`covey algos`)
//   device = "cpu"                 torch device for models and rollouts ("cpu", "cuda", "cuda:1")
//   [env]        name, num_envs, threads, [env.params] (the env's own parameters) and
//                [env.eval_params] (those that differ in evaluations)
//   [algo_params] the algorithm's hyperparameters (`covey algos` lists them with defaults)
//   [model]      network sizes and parameter sharing, the keys the algorithm's family reads
//   [train]      budget, logging, evaluation, checkpoints, stopping
//   [groups.<group>] policy = "learn" | "random" | "noop" | "scripted:<name>" | "checkpoint:<path>"
//                (default: learn),
//                algo (another algorithm of the run's family) and [groups.<group>.algo_params]
//
// Every section is checked against its declared keys: an unknown key is an InputError naming the
// file, the section and the nearest valid key; a bad value names the key, the value and the range.
// [algo_params] and [model] hold exactly the keys the chosen algorithm reads (its schema,
// covey/config/algorithm_schema.h, which covey/algos registers for every algorithm): any other
// key, even one another algorithm reads, is an InputError naming the key (section.key) and the
// algorithm, so no key is silently without effect. Nothing here needs LibTorch.
// Overrides are "section.key=value" (or "key=value" at the top); the value is read as TOML when it
// parses as such, else as a plain string (so --set env.name=mpe/simple_tag needs no quotes).
//
// A run directory's config.toml (ConfigOrigin::kRunDirectory) may come from an earlier covey,
// which named some keys differently and wrote every key it resolved, read or not. There, a renamed
// key takes its new name (an old run continues with the values it had), a removed option is
// dropped if it was off (InputError if it was on: the run cannot continue as it ran), and any
// other key the algorithm does not read is dropped; RunConfig::warning lists them all in one line.
#pragma once

#include <cstdint>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "covey/core/params.h"

namespace covey::config {

struct RunConfig {
  std::string name;
  uint64_t seed = 0;
  std::string algo;
  std::string device;
  std::string env_name;
  std::map<std::string, std::string> env_params;  // as given; the env's factory validates them
  // [env.eval_params]: env parameters that differ in evaluations (CACC's train_reward = false,
  // reference_seeding = true); they may not change the agents, observations or actions.
  std::map<std::string, std::string> eval_env_params;
  std::map<std::string, std::string> resolved_eval_env_params() const;  // env_params, then eval_env_params
  ParamValues env;        // num_envs, threads
  ParamValues algo_params;
  ParamValues model;
  ParamValues train;
  std::map<std::string, std::string> group_policy;  // group -> learn | random | noop, every group
  // Learning groups with [groups.<g>] algo or [groups.<g>.algo_params]: the algorithm they learn
  // with and its hyperparameters (the run's [algo_params] keys that algorithm reads, then the
  // group's own). Only a per_group family, or the other off-policy family beside the run's, takes
  // them (covey/config/algorithm_schema.h).
  std::map<std::string, std::string> group_algo;
  std::map<std::string, ParamValues> group_algo_params;

  // kRunDirectory only: what an earlier covey wrote that this one reads otherwise. renamed holds
  // "old -> new" ("algo_params.update_epochs -> algo_params.epochs"), ignored the dropped keys
  // with their values ("model.layers = 2"), warning the one line that says so ("" when both are
  // empty).
  std::vector<std::string> renamed, ignored;
  std::string warning;

  // The resolved configuration as TOML text: every key with its value, defaults included, so a
  // run directory says exactly what ran.
  std::string to_toml() const;
};

const std::vector<ParamDef>& env_section_params();
const std::vector<ParamDef>& train_params();

// kWritten: a config someone wrote (configs/, --set); kRunDirectory: a run directory's resolved
// config.toml, possibly an earlier covey's.
enum class ConfigOrigin { kWritten, kRunDirectory };

// Parses TOML text (`source` names it in errors) and applies the overrides.
RunConfig parse_run_config(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides = {},
                           ConfigOrigin origin = ConfigOrigin::kWritten);
// Reads and parses a file; InputError naming it when it cannot be read.
RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides = {});
// A run directory's config.toml (kRunDirectory), its warning, if any, written to `warnings`.
RunConfig load_resolved_config(const std::string& path, const std::vector<std::string>& overrides = {},
                               std::ostream* warnings = &std::cerr);

}  // namespace covey::config
