// `covey eval RUN_DIR|CHECKPOINT|POLICY_FILE [...] [--episodes N] [--stochastic] [--seed S] [--num-envs E]
// [--threads T] [--param KEY=VALUE ...] [--episode-seeds LIST] [--out FILE]`: greedy (or stochastic) evaluation of trained policies
// (covey/eval/evaluate.h), written to eval.json.
//
// --episode-seeds gives each episode its reset seed directly (the reference's evaluation seeds).
// --param KEY=VALUE overrides the trained run's env parameters where that keeps the agents,
// observations and actions (train_reward=false, reference_seeding=true).
// One target: the report for it, saved as <target>/eval.json (a policy file's: FILE.eval.json
// beside it) unless --out says otherwise.
// Several targets (runs of one config with different seeds): a report per run plus
// "across_seeds", the mean over runs of each run's mean with a 95% Student-t interval over runs;
// saved as ./eval.json unless --out says otherwise. The targets must share env and env parameters,
// compared with defaults filled in (a resumed run's checkpoint lists every parameter, a fresh run's
// only those its config gave).
// No target, `--env NAME [--policy GROUP=POLICY ...]`: the groups act by fixed policies (random,
// noop, scripted:<name>, checkpoint:<path>; random where none is named), for the baselines a
// learned team is compared with (scripted pursuers against a scripted prey); saved as ./eval.json
// unless --out says otherwise.
#include <cstdio>
#include <filesystem>
#include <map>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/eval/evaluate.h"
#include "covey/eval/statistics.h"
#include "covey/policy/fixed_policy.h"
#include "covey/policy/policy.h"

namespace covey::cli {

namespace {

struct EvalCommandOptions {
  std::vector<std::string> targets;
  int64_t episodes = 1000;
  bool stochastic = false;
  uint64_t seed = 0;
  int64_t num_envs = 200;
  int threads = 1;
  std::string out;
  std::string episode_seeds;
  bool episodes_given = false;
  std::vector<std::string> params;  // KEY=VALUE env parameters overriding the trained run's
  std::string env;                   // no target: the env the fixed policies act on
  std::vector<std::string> policies;  // no target: GROUP=POLICY
};

nlohmann::ordered_json summary_json(const eval::Summary& s, const char* mean_key, const char* std_key,
                                    const char* ci_key) {
  return {{mean_key, s.mean}, {std_key, s.std}, {ci_key, {s.ci95_low, s.ci95_high}}};
}

void run(const EvalCommandOptions& o) {
  require_at_least("--episodes", o.episodes, 1);
  require_at_least("--num-envs", o.num_envs, 1);
  require_threads("--threads", o.threads);
  eval::EvalOptions options;
  set_episodes(options, o.episodes, o.episodes_given, o.episode_seeds);
  options.stochastic = o.stochastic;
  options.seed = o.seed;
  options.num_envs = o.num_envs;
  options.threads = o.threads;

  const std::map<std::string, std::string> overrides = parse_params(o.params);
  require_targets_or_env("eval", "evaluate", !o.targets.empty(), o.env, o.policies);
  if (!o.env.empty()) {
    const EnvFactory factory(o.env, overrides);
    auto report = eval::eval_report(factory.spec(), eval::evaluate(factory, fixed_actors(factory.spec(), o.policies), options),
                                    options);
    report["policies"] = o.policies;
    print_eval_summary(report);
    const std::string path = o.out.empty() ? "eval.json" : o.out;
    write_file_atomically(path, report.dump(2) + "\n");
    std::printf("saved %s\n", path.c_str());
    return;
  }

  std::vector<nlohmann::ordered_json> reports;
  std::string env_key;
  for (const auto& target : o.targets) {
    const auto policy = policy::Policy::load(target);
    use_blas_kernels(policy.blas_kernels());
    const EnvFactory factory = trained_env(policy, overrides, target);
    const std::string key = policy.env_name() + " " + factory.params().describe();
    if (env_key.empty()) env_key = key;
    if (key != env_key) {
      throw InputError("eval: " + target + " was trained on '" + key + "', the first target on '" + env_key +
                       "': targets must share one configuration");
    }
    auto report = eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), options), options);
    report["checkpoint"] = policy.checkpoint();
    report["env_steps"] = policy.env_steps();
    reports.push_back(std::move(report));
  }

  nlohmann::ordered_json out;
  std::string path = o.out;
  if (reports.size() == 1) {
    out = reports[0];
    if (path.empty()) {
      const std::string& target = o.targets[0];
      path = std::filesystem::is_directory(target) ? (std::filesystem::path(target) / "eval.json").string()
                                                   : target + ".eval.json";
    }
    print_eval_summary(out);
  } else {
    out["env"] = reports[0]["env"];
    out["episodes"] = options.episodes;
    out["seed"] = o.seed;
    if (!options.episode_seeds.empty()) out["episode_seeds"] = options.episode_seeds;
    out["stochastic"] = o.stochastic;
    nlohmann::ordered_json across;
    across["runs"] = reports.size();
    across["groups"] = nlohmann::ordered_json::object();
    for (const auto& [group, _] : reports[0]["groups"].items()) {
      std::vector<double> means;
      for (const auto& r : reports) means.push_back(r["groups"][group]["return_mean"].get<double>());
      across["groups"][group] = summary_json(eval::summarize(means), "return_mean", "return_std", "return_ci95");
    }
    across["metrics"] = nlohmann::ordered_json::object();
    for (const auto& [metric, _] : reports[0]["metrics"].items()) {
      std::vector<double> means;
      for (const auto& r : reports) means.push_back(r["metrics"][metric]["mean"].get<double>());
      across["metrics"][metric] = summary_json(eval::summarize(means), "mean", "std", "ci95");
    }
    out["across_seeds"] = across;
    out["runs"] = reports;
    out["return_definition"] = eval::kReturnDefinition;
    if (path.empty()) path = "eval.json";
    for (const auto& r : reports) {
      std::printf("%s\n", r["checkpoint"].get<std::string>().c_str());
      print_eval_summary(r);
    }
    std::printf("across %zu runs (mean of run means, 95%% CI over runs):\n", reports.size());
    for (const auto& [group, s] : across["groups"].items()) {
      std::printf("  %-16s return %10.4f  95%% CI [%.4f, %.4f]\n", group.c_str(), s["return_mean"].get<double>(),
                  s["return_ci95"][0].get<double>(), s["return_ci95"][1].get<double>());
    }
  }
  write_file_atomically(path, out.dump(2) + "\n");
  std::printf("saved %s\n", path.c_str());
}

}  // namespace

void add_eval_command(CLI::App& app) {
  const auto [command, options] = add_command<EvalCommandOptions>(
      app, "eval", "evaluate trained policies (run directories, checkpoints or policy files) over seeded episodes; writes eval.json",
      run);
  command->add_option("targets", options->targets, "run directories or checkpoint directories");
  command->add_option("--env", options->env, "no targets: evaluate fixed policies on this env (see --policy)");
  command->add_option("--policy", options->policies,
                      "with --env: GROUP=POLICY, how a group acts (random, noop, scripted:<name>, checkpoint:<path>; "
                      "default random; repeatable)");
  command->add_option("--episodes", options->episodes, "episodes per target")
      ->capture_default_str()
      ->each([given = &options->episodes_given](const std::string&) { *given = true; });
  add_param_option(command, options->params,
                   "env parameter overriding the trained run's, KEY=VALUE (repeatable): for evaluation-only "
                   "settings such as train_reward=false or reference_seeding=true, or another team size (N=6) "
                   "for a policy that reads any");
  command->add_option("--episode-seeds", options->episode_seeds,
                      "reset seeds of the episodes, FIRST:END:STEP (END exclusive) or a comma list; with an "
                      "env's reference_seeding=true these are the reference's seeds (CACC: 2000:2500:10)");
  command->add_flag("--stochastic", options->stochastic, "sample actions instead of taking the greedy one");
  command->add_option("--seed", options->seed, "evaluation seed: episode j starts from (seed, j)")
      ->check(non_negative_seed())->capture_default_str();
  command->add_option("--num-envs", options->num_envs, "envs stepped together")->capture_default_str();
  command->add_option("--threads", options->threads, "env threads")->capture_default_str();
  command->add_option("--out", options->out, "where to write the report (default: TARGET/eval.json, FILE.eval.json "
                                             "for a policy file, or ./eval.json for several targets)");
}

}  // namespace covey::cli
