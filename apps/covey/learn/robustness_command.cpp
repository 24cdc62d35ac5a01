// `covey robustness RUN_DIR|CHECKPOINT|POLICY_FILE [--rho 0,0.1,0.2,0.5] [--on actions|states|both]
// [--safe env|return_positive|any_positive] [--episodes N] [--seed S] [--stochastic] [--num-envs E]
// [--threads T] [--param KEY=VALUE ...] [--out FILE]`, or `--env NAME [--policy GROUP=POLICY ...]`
// for fixed policies (a scripted expert): safety robustness, SR(rho) with its Wilson interval and
// the evaluation's figures per perturbation size (covey/eval/robustness.h), written to
// robustness.json (TARGET/robustness.json, FILE.robustness.json beside a policy file, or
// ./robustness.json with --env) unless --out says otherwise.
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/eval/robustness.h"
#include "covey/policy/policy.h"

namespace covey::cli {

namespace {

struct RobustnessCommandOptions {
  std::string target;
  std::string rho = "0,0.1,0.2,0.5";
  std::string on = "actions";
  std::string safe = "env";
  int64_t episodes = 1000;
  bool stochastic = false;
  uint64_t seed = 0;
  int64_t num_envs = 200;
  int threads = 1;
  std::string out;
  std::vector<std::string> params;
  std::string env;
  std::vector<std::string> policies;
};

std::vector<double> parse_rhos(const std::string& text) {
  std::vector<double> rhos;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(value >= 0.0 && value <= 1.0)) {
      throw InputError("--rho: '" + item + "' is not a number in [0, 1] (give a comma list, such as 0,0.1,0.2,0.5)");
    }
    rhos.push_back(value);
  }
  if (rhos.empty()) throw InputError("--rho: give at least one perturbation size");
  return rhos;
}

void run(const RobustnessCommandOptions& o) {
  require_at_least("--episodes", o.episodes, 1);
  require_at_least("--num-envs", o.num_envs, 1);
  require_threads("--threads", o.threads);
  eval::RobustnessOptions options;
  options.rhos = parse_rhos(o.rho);
  if (o.on != "actions" && o.on != "states" && o.on != "both") {
    throw InputError("--on '" + o.on + "' is not one of actions|states|both");
  }
  options.on.actions = o.on != "states";
  options.on.observations = o.on != "actions";
  options.rule = eval::parse_safety_rule(o.safe);
  options.eval.episodes = o.episodes;
  options.eval.stochastic = o.stochastic;
  options.eval.seed = o.seed;
  options.eval.num_envs = o.num_envs;
  options.eval.threads = o.threads;
  const std::map<std::string, std::string> overrides = parse_params(o.params);
  require_targets_or_env("robustness", "measure", !o.target.empty(), o.env, o.policies);

  nlohmann::ordered_json report;
  std::string path = o.out;
  if (!o.env.empty()) {
    const EnvFactory factory(o.env, overrides);
    report = eval::robustness_report(factory, [&] { return fixed_actors(factory.spec(), o.policies); }, options);
    report["policies"] = o.policies;
    if (path.empty()) path = "robustness.json";
  } else {
    const auto policy = policy::Policy::load(o.target);
    use_blas_kernels(policy.blas_kernels());
    const EnvFactory factory = trained_env(policy, overrides, o.target);
    report = eval::robustness_report(factory, [&] { return policy.actors(); }, options);
    report["checkpoint"] = policy.checkpoint();
    report["env_steps"] = policy.env_steps();
    if (path.empty()) {
      path = std::filesystem::is_directory(o.target) ? (std::filesystem::path(o.target) / "robustness.json").string()
                                                     : o.target + ".robustness.json";
    }
  }
  std::printf("safety robustness (%s perturbed, %lld episodes each, safe: %s):\n", report["on"].get<std::string>().c_str(),
              static_cast<long long>(o.episodes), report["safety"]["doc"].get<std::string>().c_str());
  for (const auto& level : report["levels"]) {
    std::printf("  rho %.3g  SR %.4f  95%% CI [%.4f, %.4f]", level["rho"].get<double>(), level["safe_rate"].get<double>(),
                level["safe_ci95"][0].get<double>(), level["safe_ci95"][1].get<double>());
    for (const auto& [group, s] : level["groups"].items()) {
      std::printf("  %s return %.4f", group.c_str(), s["return_mean"].get<double>());
    }
    std::printf("\n");
  }
  write_file_atomically(path, report.dump(2) + "\n");
  std::printf("saved %s\n", path.c_str());
}

}  // namespace

void add_robustness_command(CLI::App& app) {
  const auto [command, options] = add_command<RobustnessCommandOptions>(
      app, "robustness",
      "safety robustness: the share of safe episodes while actions or observations are perturbed, per perturbation "
      "size; writes robustness.json",
      run);
  command->add_option("target", options->target, "a run directory, checkpoint directory or policy file");
  command->add_option("--env", options->env, "no target: measure fixed policies on this env (see --policy)");
  command->add_option("--policy", options->policies,
                      "with --env: GROUP=POLICY, how a group acts (random, noop, scripted:<name>, checkpoint:<path>; "
                      "default random; repeatable)");
  command->add_option("--rho", options->rho, "perturbation sizes, a comma list in [0, 1]")->capture_default_str();
  command->add_option("--on", options->on, "what is perturbed: actions, states (observations) or both")
      ->capture_default_str();
  command->add_option("--safe", options->safe,
                      "what makes an episode safe: env (the env's rule: no collision, crash...), return_positive or "
                      "any_positive (the maritime study's reward-based readings)")
      ->capture_default_str();
  command->add_option("--episodes", options->episodes, "episodes per perturbation size")->capture_default_str();
  add_param_option(command, options->params, "env parameter overriding the trained run's, KEY=VALUE (repeatable)");
  command->add_flag("--stochastic", options->stochastic, "sample actions instead of taking the greedy one");
  command->add_option("--seed", options->seed, "evaluation seed: episode j starts from (seed, j)")
      ->check(non_negative_seed())->capture_default_str();
  command->add_option("--num-envs", options->num_envs, "envs stepped together")->capture_default_str();
  command->add_option("--threads", options->threads, "env threads")->capture_default_str();
  command->add_option("--out", options->out,
                      "where to write the report (default: TARGET/robustness.json, FILE.robustness.json for a policy "
                      "file, or ./robustness.json with --env)");
}

}  // namespace covey::cli
