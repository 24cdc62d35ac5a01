// Shared by the learning commands: training a run as the program does, the env and the actors an
// evaluation or a replay runs, and printing an evaluation report.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/registry.h"
#include "covey/eval/evaluate.h"
#include "covey/policy/actor.h"
#include "covey/policy/policy.h"
#include "covey/train/trainer.h"

namespace covey::cli {

// train::train() with LibTorch's threads and OpenBLAS's kernels set by the run's
// train.torch_threads and train.blas_kernels first: process-wide settings, so the program makes
// them, not the library.
train::TrainSummary run_training(const config::RunConfig& config, const train::TrainOptions& options);
// Selects OpenBLAS's kernels by a train.blas_kernels value (covey/train/process_setup.h), as a
// run's training or a loaded policy's (Policy::blas_kernels()) asks, and says which ones run
// when the value is not the default.
void use_blas_kernels(const std::string& kernels);

// An evaluation's episodes by --episodes and --episode-seeds: the listed seeds, when given, fix
// them and must agree with an --episodes the user gave (InputError otherwise).
void set_episodes(eval::EvalOptions& options, int64_t episodes, bool episodes_given, const std::string& episode_seeds);

// Every group's actor by a --policy GROUP=POLICY list (random where none is named: fixed policies
// as covey/policy/fixed_policy.h names them); InputError for a group the env does not have, one
// named twice, or a policy that does not fit it.
std::vector<std::shared_ptr<policy::Actor>> fixed_actors(const EnvSpec& spec, const std::vector<std::string>& policies);
// A command over trained policies (targets) or fixed ones (--env, with --policy): InputError,
// naming `command` and what it does to them (`verb`: "evaluate"), unless exactly one is given
// and --policy comes with --env.
void require_targets_or_env(const std::string& command, const std::string& verb, bool has_targets,
                            const std::string& env, const std::vector<std::string>& policies);
// The policy each group acts by under that list, in spec order ("random" where none is named);
// the same InputErrors for the list's form and its groups.
std::vector<std::string> fixed_policy_names(const EnvSpec& spec, const std::vector<std::string>& policies);

// The env a loaded policy acts on: its run's env and parameters with `overrides` (--param) on top,
// which must keep the agents, observations and actions it was trained on (InputError naming
// `target` otherwise).
EnvFactory trained_env(const policy::Policy& policy, const std::map<std::string, std::string>& overrides,
                       const std::string& target);

// Debian's Chart.js (libjs-chart.js), which covey's pages inline; InputError naming the missing file
// and the package otherwise (`command` says who needs it).
std::string chartjs_source(const std::string& command);
// JSON made safe inside <script>: "</" would end the element.
std::string script_safe(std::string json);

// One line per group ("agent: return -10.21 +- 0.12 (95% CI [-10.33, -10.09]) over 1000 episodes")
// and per metric.
void print_eval_summary(const nlohmann::ordered_json& report);

}  // namespace covey::cli
