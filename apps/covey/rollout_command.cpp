// `covey rollout --env X --episodes N [--seed S] [--param k=v ...] [--action K]
// [--episode-seeds LIST] [--json]`: a uniform random policy (or, with --action K, every agent of
// every Discrete group always taking action K) on one env, reporting mean episode return per
// group and the mean of each episode metric.
//
// Episode e starts with reset(derive_seed(S, 0, e)), the seed VectorEnv gives env 0's e-th episode,
// so a rollout and env 0 of a batch see the same starts; with --episode-seeds, episode e resets
// with the e-th listed seed itself (a reference's evaluation seeds, as covey eval takes them). The policy draws from its own stream
// (derive_seed(S, kPolicyStream)): Discrete uniformly over the legal actions, Box uniformly inside
// its bounds. A group's episode return is the sum over steps of the mean reward over its agents.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/core/random.h"

namespace covey::cli {

namespace {

// A stream index no VectorEnv env index reaches, so policy draws never alias env resets.
constexpr uint64_t kPolicyStream = ~0ULL;

struct RolloutOptions {
  EnvOptions env;
  int64_t episodes = 10;
  uint64_t seed = 0;
  int64_t action = -1;  // >= 0: the constant action
  std::string episode_seeds;
  bool json = false;
};

struct MeanStd {
  double mean = 0, std = 0;
};

MeanStd mean_std(const std::vector<double>& xs) {
  MeanStd out;
  for (double x : xs) out.mean += x;
  out.mean /= static_cast<double>(xs.size());
  for (double x : xs) out.std += (x - out.mean) * (x - out.mean);
  out.std = std::sqrt(out.std / static_cast<double>(xs.size()));  // population std over episodes
  return out;
}

class RandomPolicy {
 public:
  RandomPolicy(const EnvSpec& spec, uint64_t seed, int64_t constant)
      : spec_(spec), random_(seed), constant_(constant), actions_(spec) {
    if (constant >= 0) require_constant_action(spec, constant);
  }

  const ActionSlot& act(const OutputSlot& out) {
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      const AgentGroup& group = spec_.groups[g];
      if (group.action_space.is_discrete()) {
        const int64_t n = group.action_space.n();
        const uint8_t* mask = out.groups[g].action_mask;
        for (int64_t i = 0; i < group.num_agents(); ++i) {
          actions_.discrete[g][i] = constant_ >= 0 ? static_cast<int32_t>(constant_)
                                                   : draw_discrete(n, mask ? mask + i * n : nullptr);
        }
      } else {
        const auto& low = group.action_space.low();
        const auto& high = group.action_space.high();
        const int64_t dim = group.action_size();
        for (int64_t i = 0; i < group.num_agents(); ++i) {
          for (int64_t d = 0; d < dim; ++d) {
            actions_.box[g][i * dim + d] = static_cast<float>(random_.uniform(low[d], high[d]));
          }
        }
      }
    }
    return actions_.slot;
  }

 private:
  int32_t draw_discrete(int64_t n, const uint8_t* mask) {
    if (!mask) return static_cast<int32_t>(random_.integer_below(n));
    int64_t legal = 0;
    for (int64_t k = 0; k < n; ++k) legal += mask[k] != 0;
    if (legal == 0) throw std::runtime_error("env " + spec_.name + " offered an agent no legal action");
    int64_t pick = random_.integer_below(legal);
    for (int64_t k = 0; k < n; ++k) {
      if (mask[k] && pick-- == 0) return static_cast<int32_t>(k);
    }
    return 0;  // unreachable
  }

  const EnvSpec& spec_;
  FastRandom random_;
  int64_t constant_;
  EnvActions actions_;
};

void run(const RolloutOptions& options) {
  require_at_least("--episodes", options.episodes, 1);
  const EnvFactory factory = make_factory(options.env);
  const std::unique_ptr<Env> env = factory.make();
  const EnvSpec& spec = env->spec();
  EnvOutputs outputs(spec);
  RandomPolicy policy(spec, derive_seed(options.seed, kPolicyStream), options.action);
  const std::vector<uint64_t> listed = options.episode_seeds.empty() ? std::vector<uint64_t>{}
                                                                     : parse_episode_seeds(options.episode_seeds);
  const int64_t episodes = listed.empty() ? options.episodes : static_cast<int64_t>(listed.size());

  std::vector<std::vector<double>> returns(spec.groups.size());  // [group][episode]
  std::vector<std::vector<double>> metrics(spec.metrics.size());  // [metric][episode]
  std::vector<double> lengths;
  for (int64_t e = 0; e < episodes; ++e) {
    env->reset(listed.empty() ? derive_seed(options.seed, 0, static_cast<uint64_t>(e)) : listed[e], outputs.slot);
    std::vector<double> episode_return(spec.groups.size(), 0.0);
    int64_t steps = 0;
    do {
      env->step(policy.act(outputs.slot), outputs.slot);
      ++steps;
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        double sum = 0;
        for (double r : outputs.groups[g].reward) sum += r;
        episode_return[g] += sum / static_cast<double>(spec.groups[g].num_agents());
      }
      if (steps > spec.episode_limit) {
        throw std::runtime_error("env " + spec.name + " ran past its episode limit of " +
                                 std::to_string(spec.episode_limit) + " steps without ending the episode");
      }
    } while (!outputs.episode_end);
    for (size_t g = 0; g < spec.groups.size(); ++g) returns[g].push_back(episode_return[g]);
    for (size_t m = 0; m < spec.metrics.size(); ++m) metrics[m].push_back(outputs.metrics[m]);
    lengths.push_back(static_cast<double>(steps));
  }

  const MeanStd length = mean_std(lengths);
  if (options.json) {
    nlohmann::ordered_json out = {{"env", spec.name},
                          {"params", factory.params().describe()},
                          {"policy", options.action >= 0 ? "action " + std::to_string(options.action) : "random"},
                          {"episodes", episodes},
                          {"seed", options.seed},
                          {"mean_episode_length", length.mean}};
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const MeanStd r = mean_std(returns[g]);
      out["returns"][spec.groups[g].name] = {{"mean", r.mean}, {"std", r.std}};
    }
    out["metrics"] = nlohmann::ordered_json::object();
    for (size_t m = 0; m < spec.metrics.size(); ++m) {
      const MeanStd v = mean_std(metrics[m]);
      out["metrics"][spec.metrics[m].name] = {{"mean", v.mean}, {"std", v.std}};
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  const std::string policy_name = options.action >= 0 ? "constant action " + std::to_string(options.action) : "random policy";
  std::printf("%s (%s), %s, %lld episodes, seed %llu, mean length %.1f steps\n", spec.name.c_str(),
              factory.params().describe().c_str(), policy_name.c_str(), static_cast<long long>(episodes),
              static_cast<unsigned long long>(options.seed), length.mean);
  std::printf("episode return per group (sum over steps of the group's mean agent reward), mean +- std:\n");
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const MeanStd r = mean_std(returns[g]);
    std::printf("  %-20s %12.4f +- %.4f\n", spec.groups[g].name.c_str(), r.mean, r.std);
  }
  std::printf("episode metrics, mean +- std:\n");
  if (spec.metrics.empty()) std::printf("  (none)\n");
  for (size_t m = 0; m < spec.metrics.size(); ++m) {
    const MeanStd v = mean_std(metrics[m]);
    std::printf("  %-20s %12.4f +- %.4f\n", spec.metrics[m].name.c_str(), v.mean, v.std);
  }
}

}  // namespace

void add_rollout_command(CLI::App& app) {
  const auto [command, options] = add_command<RolloutOptions>(
      app, "rollout",
      "run a uniform random policy on one env; print the mean (and std) episode return per group, where a "
      "group's return is the sum over steps of the mean reward over its agents, and the mean of each "
      "episode metric",
      run);
  add_env_options(command, options->env);
  command->add_option("--episodes", options->episodes, "number of episodes")->capture_default_str();
  command->add_option("--seed", options->seed, "root seed: episode e resets with derive_seed(seed, 0, e)")
      ->check(non_negative_seed())
      ->capture_default_str();
  command->add_option("--action", options->action,
                      "every agent always takes this Discrete action (a constant policy) instead of random ones")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--episode-seeds", options->episode_seeds,
                      "reset episode e with the e-th seed itself: FIRST:END:STEP (END exclusive) or a comma list; "
                      "replaces --episodes");
  command->add_flag("--json", options->json, "print JSON instead of text");
}

}  // namespace covey::cli
