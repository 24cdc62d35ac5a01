#include "apps/covey/learn/learn_common.h"

#include <cstdio>

#include <filesystem>

#include "apps/covey/cli_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/policy/fixed_policy.h"
#include "covey/train/process_setup.h"

#ifndef COVEY_CHARTJS
#define COVEY_CHARTJS "/usr/share/javascript/chart.js/chart.min.js"  // Debian's libjs-chart.js
#endif

namespace covey::cli {

std::string chartjs_source(const std::string& command) {
  if (!std::filesystem::exists(COVEY_CHARTJS)) {
    throw InputError(std::string(COVEY_CHARTJS) + " is missing: " + command +
                     " inlines Debian's Chart.js (apt-get install libjs-chart.js, which make deps does)");
  }
  return read_file(COVEY_CHARTJS);
}

std::string script_safe(std::string json) {
  for (size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 2)) json.replace(at, 2, "<\\/");
  return json;
}

void use_blas_kernels(const std::string& kernels) {
  const std::string in_use = train::select_blas_kernels(kernels);
  if (kernels == "openblas") return;
  std::printf("blas_kernels = %s: %s\n", kernels.c_str(),
              in_use.empty() ? "the BLAS is not a runtime-dispatching OpenBLAS and keeps its kernels"
                             : ("OpenBLAS runs its " + in_use + " kernels").c_str());
}

train::TrainSummary run_training(const config::RunConfig& config, const train::TrainOptions& options) {
  train::set_torch_threads(config.train.get_int("torch_threads"));
  use_blas_kernels(config.train.get_choice("blas_kernels"));
  return train::train(config, options);
}

std::vector<std::string> fixed_policy_names(const EnvSpec& spec, const std::vector<std::string>& policies) {
  std::map<std::string, std::string> by_group;
  for (const auto& p : policies) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--policy '" + p + "' must have the form GROUP=POLICY");
    const std::string group = p.substr(0, eq);
    if (!by_group.emplace(group, p.substr(eq + 1)).second) throw InputError("--policy names group " + group + " twice");
  }
  std::vector<std::string> names;
  for (const auto& group : spec.groups) {
    const auto it = by_group.find(group.name);
    names.push_back(it == by_group.end() ? "random" : it->second);
    if (it != by_group.end()) by_group.erase(it);
  }
  if (!by_group.empty()) {
    std::string groups;
    for (const auto& g : spec.groups) groups += (groups.empty() ? "" : ", ") + g.name;
    throw InputError("--policy names group " + by_group.begin()->first + ", which " + spec.name +
                     " does not have (its groups: " + groups + ")");
  }
  return names;
}

std::vector<std::shared_ptr<policy::Actor>> fixed_actors(const EnvSpec& spec, const std::vector<std::string>& policies) {
  const std::vector<std::string> names = fixed_policy_names(spec, policies);
  std::vector<std::shared_ptr<policy::Actor>> actors;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    try {
      actors.push_back(policy::scripted_actor(policy::make_fixed_policy(names[g], spec.name, spec.groups[g])));
    } catch (const InputError& e) {
      throw InputError("--policy " + spec.groups[g].name + "=" + names[g] + ": " + e.what());
    }
  }
  return actors;
}


void require_targets_or_env(const std::string& command, const std::string& verb, bool has_targets,
                            const std::string& env, const std::vector<std::string>& policies) {
  if (has_targets == !env.empty()) {
    throw InputError(has_targets ? command + ": --env " + verb + "s fixed policies and takes no targets"
                                 : command + ": name the runs, checkpoints or policy files to " + verb +
                                       ", or --env with --policy GROUP=POLICY for fixed policies");
  }
  if (!policies.empty() && env.empty()) throw InputError(command + ": --policy needs --env (and no targets)");
}

void set_episodes(eval::EvalOptions& options, int64_t episodes, bool episodes_given, const std::string& episode_seeds) {
  options.episodes = episodes;
  if (episode_seeds.empty()) return;
  options.episode_seeds = parse_episode_seeds(episode_seeds);
  const auto listed = static_cast<int64_t>(options.episode_seeds.size());
  if (episodes_given && episodes != listed) {
    throw InputError("--episodes " + std::to_string(episodes) + " disagrees with --episode-seeds, which lists " +
                     std::to_string(listed) + " episodes");
  }
  options.episodes = listed;
}

EnvFactory trained_env(const policy::Policy& policy, const std::map<std::string, std::string>& overrides,
                       const std::string& target) {
  std::map<std::string, std::string> params = policy.env_params();
  for (const auto& [key, value] : overrides) params[key] = value;
  EnvFactory factory(policy.env_name(), params);
  if (!overrides.empty()) {
    const std::string why = policy.unfit_reason(factory.spec());
    if (!why.empty()) {
      throw InputError("--param: the overridden env's agents, observations or actions differ from those " + target +
                       " was trained on: " + why +
                       ". Only parameters that keep them (such as train_reward or reference_seeding) can change "
                       "for evaluation, or the team size for a policy that reads any (docs/encoders.md)");
    }
  }
  return factory;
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
