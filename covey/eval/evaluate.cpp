#include "covey/eval/evaluate.h"

#include "covey/core/error.h"

#include <cmath>

#include "covey/core/random.h"
#include "covey/env/vector_env.h"
#include "covey/eval/statistics.h"

namespace covey::eval {

const char* const kReturnDefinition =
    "per agent: the sum of its rewards over the episode (undiscounted); per group: the mean of its agents' "
    "returns; reported: the mean over episodes";

namespace {

constexpr uint64_t kSamplingStream = 0x73616D706C65ULL;  // "sample"

uint64_t sampling_seed(uint64_t seed, int64_t episode) {
  return derive_seed(derive_seed(seed, kSamplingStream), static_cast<uint64_t>(episode));
}

// Box-Muller from two uniforms of the episode's generator.
double standard_normal(FastRandom& rng) {
  const double u1 = 1.0 - rng.next_double();  // (0, 1]
  const double u2 = rng.next_double();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// hidden: a recurrent actor's state [B, A, H], advanced in place (undefined for an MLP).
void act_learned(VectorEnv& env, int g, nn::GroupActorCritic& model, bool stochastic, std::vector<FastRandom>& rngs,
                 torch::Device device, torch::Tensor& hidden) {
  torch::InferenceMode inference;
  auto obs = train::obs_tensor(env, g, device);
  auto mask = train::action_mask_tensor(env, g, device);
  torch::Tensor next;
  auto dist = model->recurrent() ? model->policy(model->actor_input(obs), mask, hidden, &next)
                                 : model->policy(model->actor_input(obs), mask);
  if (model->recurrent()) hidden = next;
  if (!stochastic) {
    train::write_actions(env, g, dist.mode());
    return;
  }
  const auto& group = env.spec().groups[g];
  const int64_t b = env.num_envs(), a = group.num_agents();
  if (dist.discrete()) {
    write_sampled_actions(env, g, dist.probs(), rngs);
    return;
  }
  auto mean = dist.mean().to(torch::kCPU).contiguous();
  auto std = dist.std().to(torch::kCPU).contiguous();
  const int64_t d = group.action_size();
  const float* m = mean.data_ptr<float>();
  const float* s = std.data_ptr<float>();
  float* out = env.box_actions(g);
  for (int64_t k = 0; k < b; ++k) {
    for (int64_t j = 0; j < a * d; ++j) {
      const int64_t e = k * a * d + j;
      out[e] = static_cast<float>(m[e] + s[e] * standard_normal(rngs[k]));
    }
  }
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

void write_sampled_actions(VectorEnv& env, int g, const torch::Tensor& probs_in, std::vector<FastRandom>& rngs) {
  const auto& group = env.spec().groups[g];
  const int64_t b = env.num_envs(), a = group.num_agents();
  auto probs = probs_in.to(torch::kCPU).to(torch::kFloat64).contiguous();
  const int64_t n = probs.size(-1);
  const double* p = probs.data_ptr<double>();
  int32_t* out = env.discrete_actions(g);
  for (int64_t k = 0; k < b; ++k) {
    for (int64_t i = 0; i < a; ++i) {
      const double* row = p + (k * a + i) * n;
      const double u = rngs[k].next_double();
      double total = 0;
      for (int64_t c = 0; c < n; ++c) total += row[c];
      double acc = 0;
      int64_t pick = n - 1;
      for (int64_t c = 0; c < n; ++c) {
        acc += row[c];
        if (u * total < acc && row[c] > 0) {
          pick = c;
          break;
        }
      }
      while (pick > 0 && row[pick] == 0) --pick;  // never an illegal action from rounding
      out[k * a + i] = static_cast<int32_t>(pick);
    }
  }
}

EvalResult evaluate(const EnvFactory& factory, const std::vector<GroupActor>& actors, const EvalOptions& options) {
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
  train::EpisodeReturns returns(env);
  std::vector<torch::Tensor> hidden(spec.groups.size());
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    if (actors[g].model && actors[g].model->recurrent()) {
      hidden[g] = torch::zeros({envs, spec.groups[g].num_agents(), actors[g].model->hidden_size()},
                               torch::TensorOptions().device(options.device));
    }
  }
  std::vector<size_t> policy_metric_counts(actors.size(), 0);  // per actor: how many figures it reports
  for (size_t a = 0; a < actors.size(); ++a) {
    if (!actors[a].stateful) continue;
    actors[a].stateful->start(env, options.seed);
    const auto specs = actors[a].stateful->episode_metric_specs();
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
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const auto& actor = actors[g];
      if (actor.stateful) {
        actor.stateful->act(env, static_cast<int>(g), options.stochastic, rngs);
      } else if (actor.model) {
        auto model = actor.model;
        act_learned(env, static_cast<int>(g), model, options.stochastic, rngs, options.device, hidden[g]);
      } else {
        train::act_fixed(env, static_cast<int>(g), actor.fixed, rngs.data(), rngs.size());
      }
    }
    count_actions(env, options.episodes, result.action_counts);
    env.step();
    returns.add_step(env);
    for (int64_t k = 0; k < envs && !result.policy_metric_specs.empty(); ++k) {
      const int64_t j = env.episode_number(k) - envs;  // the episode that just ended, if it did
      if (!env.episode_ended()[k] || j >= options.episodes) continue;
      size_t m = 0;
      for (size_t a = 0; a < actors.size(); ++a) {
        if (policy_metric_counts[a] == 0) continue;
        policy_values.assign(policy_metric_counts[a], 0.0);
        actors[a].stateful->episode_metrics(k, policy_values.data());
        for (double v : policy_values) result.policy_metrics[m++][j] = v;
      }
    }
    for (const auto& actor : actors) {
      if (actor.stateful) actor.stateful->stepped(env);
    }
    auto restarts = 1.0 - train::episode_ended_tensor(env).to(torch::kFloat32).to(options.device).view({-1, 1, 1});
    for (auto& h : hidden) {
      if (h.defined()) h = h * restarts;  // a new episode starts from a zero state
    }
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
