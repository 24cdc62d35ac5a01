#include "covey/eval/evaluate.h"

#include "covey/core/error.h"

#include "covey/core/random.h"
#include "covey/env/episode_returns.h"
#include "covey/env/vector_env.h"
#include "covey/eval/statistics.h"
#include "covey/policy/acting.h"

namespace covey::eval {

const char* const kReturnDefinition =
    "per agent: the sum of its rewards over the episode (undiscounted); per group: the mean of its agents' "
    "returns; reported: the mean over episodes";

namespace {

constexpr uint64_t kSamplingStream = 0x73616D706C65ULL;  // "sample"

uint64_t sampling_seed(uint64_t seed, int64_t episode) {
  return derive_seed(derive_seed(seed, kSamplingStream), static_cast<uint64_t>(episode));
}

// Adds the actions about to be taken in envs whose episode is one of the first `episodes`.
void count_actions(VectorEnv& env, int64_t episodes, std::vector<std::vector<int64_t>>& counts) {
  for (size_t g = 0; g < counts.size(); ++g) {
    if (counts[g].empty()) continue;
    const int64_t agents = env.spec().groups[g].num_agents();
    const int32_t* actions = env.discrete_actions(static_cast<int>(g));
    const auto& active = env.group(static_cast<int>(g)).active;
    for (int64_t k = 0; k < env.num_envs(); ++k) {
      if (env.episode_number(k) >= episodes) continue;
      for (int64_t i = 0; i < agents; ++i) {
        if (active[k * agents + i]) ++counts[g][actions[k * agents + i]];
      }
    }
  }
}

}  // namespace

EvalResult evaluate(const EnvFactory& factory, const std::vector<std::shared_ptr<policy::Actor>>& actors,
                    const EvalOptions& options) {
  const int64_t envs = std::max<int64_t>(1, std::min(options.num_envs, options.episodes));
  if (!options.episode_seeds.empty() && static_cast<int64_t>(options.episode_seeds.size()) != options.episodes) {
    throw InputError("evaluation: " + std::to_string(options.episode_seeds.size()) + " episode seeds for " +
                     std::to_string(options.episodes) + " episodes");
  }
  VectorEnv env(factory, envs, options.seed, options.threads, VectorEnv::SeedScheme::kPerEpisode, options.episode_seeds);
  const EnvSpec& spec = env.spec();
  EvalResult result;
  result.episodes = options.episodes;
  result.group_returns.assign(spec.groups.size(), std::vector<double>(options.episodes, 0.0));
  result.metrics.assign(spec.metrics.size(), std::vector<double>(options.episodes, 0.0));
  std::vector<FastRandom> rngs;
  for (int64_t k = 0; k < envs; ++k) rngs.emplace_back(sampling_seed(options.seed, env.episode_number(k)));
  EpisodeReturns returns(env);
  if (actors.size() != spec.groups.size()) {
    throw InputError("evaluation: " + std::to_string(actors.size()) + " actors for the " +
                     std::to_string(spec.groups.size()) + " groups of " + spec.name);
  }
  std::vector<size_t> policy_metric_counts(actors.size(), 0);  // per actor: how many figures it reports
  for (size_t a = 0; a < actors.size(); ++a) {
    actors[a]->start(env, options.seed);
    const auto specs = actors[a]->episode_metric_specs();
    policy_metric_counts[a] = specs.size();
    result.policy_metric_specs.insert(result.policy_metric_specs.end(), specs.begin(), specs.end());
  }
  result.policy_metrics.assign(result.policy_metric_specs.size(), std::vector<double>(options.episodes, 0.0));
  std::vector<double> policy_values;
  result.action_counts.resize(spec.groups.size());
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    if (spec.groups[g].action_space.is_discrete()) result.action_counts[g].assign(spec.groups[g].action_space.n(), 0);
  }
  int64_t finished = 0;
  while (finished < options.episodes) {
    for (size_t g = 0; g < spec.groups.size(); ++g) actors[g]->act(env, static_cast<int>(g), options.stochastic, rngs);
    count_actions(env, options.episodes, result.action_counts);
    if (options.observer) options.observer->before_step(env);
    env.step();
    if (options.observer) options.observer->after_step(env);
    returns.add_step(env);
    for (int64_t k = 0; k < envs && !result.policy_metric_specs.empty(); ++k) {
      const int64_t j = env.episode_number(k) - envs;  // the episode that just ended, if it did
      if (!env.episode_ended()[k] || j >= options.episodes) continue;
      size_t m = 0;
      for (size_t a = 0; a < actors.size(); ++a) {
        if (policy_metric_counts[a] == 0) continue;
        policy_values.assign(policy_metric_counts[a], 0.0);
        actors[a]->episode_metrics(k, policy_values.data());
        for (double v : policy_values) result.policy_metrics[m++][j] = v;
      }
    }
    for (const auto& actor : actors) actor->stepped(env);
    for (int64_t k = 0; k < envs; ++k) {
      if (!env.episode_ended()[k]) continue;
      const int64_t j = env.episode_number(k) - envs;  // the episode that just ended
      const auto group_returns = returns.finish(k);
      if (j < options.episodes) {
        for (size_t g = 0; g < group_returns.size(); ++g) result.group_returns[g][j] = group_returns[g];
        for (size_t m = 0; m < spec.metrics.size(); ++m) {
          result.metrics[m][j] = env.final_metrics()[k * spec.num_metrics() + m];
        }
        ++finished;
      }
      rngs[k] = FastRandom(sampling_seed(options.seed, env.episode_number(k)));
    }
  }
  return result;
}

nlohmann::ordered_json eval_report(const EnvSpec& spec, const EvalResult& result, const EvalOptions& options) {
  nlohmann::ordered_json out;
  out["env"] = spec.name;
  out["episodes"] = result.episodes;
  out["seed"] = options.seed;
  out["stochastic"] = options.stochastic;
  if (!options.episode_seeds.empty()) out["episode_seeds"] = options.episode_seeds;
  out["groups"] = nlohmann::ordered_json::object();
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const Summary s = summarize(result.group_returns[g]);
    out["groups"][spec.groups[g].name] = {
        {"return_mean", s.mean}, {"return_std", s.std}, {"return_ci95", {s.ci95_low, s.ci95_high}}};
  }
  out["metrics"] = nlohmann::ordered_json::object();
  for (size_t m = 0; m < spec.metrics.size(); ++m) {
    const Summary s = summarize(result.metrics[m]);
    out["metrics"][spec.metrics[m].name] = {{"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci95_low, s.ci95_high}}};
  }
  for (size_t m = 0; m < result.policy_metric_specs.size(); ++m) {
    const Summary s = summarize(result.policy_metrics[m]);
    out["metrics"][result.policy_metric_specs[m].name] = {
        {"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci95_low, s.ci95_high}}};
  }
  out["action_histogram"] = nlohmann::ordered_json::object();
  for (size_t g = 0; g < spec.groups.size() && g < result.action_counts.size(); ++g) {
    const auto& counts = result.action_counts[g];
    if (counts.empty()) continue;
    int64_t total = 0;
    for (int64_t c : counts) total += c;
    std::vector<double> fractions;
    for (int64_t c : counts) fractions.push_back(total ? static_cast<double>(c) / static_cast<double>(total) : 0.0);
    out["action_histogram"][spec.groups[g].name] = fractions;
  }
  out["return_definition"] = kReturnDefinition;
  return out;
}

}  // namespace covey::eval
