#include "covey/eval/robustness.h"

#include <algorithm>
#include <cmath>

#include "covey/core/error.h"
#include "covey/eval/statistics.h"

namespace covey::eval {

namespace {

class PerturbedActor final : public policy::Actor {
 public:
  PerturbedActor(std::shared_ptr<policy::Actor> inner, const Perturbation& p) : inner_(std::move(inner)), p_(p) {}

  void start(const VectorEnv& env, uint64_t seed) override { inner_->start(env, seed); }
  void stepped(const VectorEnv& env) override { inner_->stepped(env); }
  std::vector<MetricDef> episode_metric_specs() const override { return inner_->episode_metric_specs(); }
  void episode_metrics(int64_t env, double* out) const override { inner_->episode_metrics(env, out); }

  void act(VectorEnv& env, int g, bool stochastic, std::vector<FastRandom>& rngs) override {
    if (p_.rho == 0.0) {
      inner_->act(env, g, stochastic, rngs);
      return;
    }
    const AgentGroup& group = env.spec().groups[g];
    const int64_t envs = env.num_envs(), agents = group.num_agents(), d = group.obs_size();
    float* obs = env.observations(g);
    if (p_.observations) {
      // What the actor sees is perturbed; the true observations come back after it has acted.
      true_obs_.assign(obs, obs + envs * agents * d);
      const auto& active = env.group(g).active;
      for (int64_t k = 0; k < envs; ++k) {
        for (int64_t i = 0; i < agents; ++i) {
          if (!active[k * agents + i]) continue;  // an empty slot's observation stays zero
          float* o = obs + (k * agents + i) * d;
          for (int64_t e = 0; e < d; ++e) {
            const float scale = group.obs_scale[static_cast<size_t>(e)];
            if (scale > 0) o[e] += static_cast<float>(rngs[k].uniform(-p_.rho, p_.rho) * scale);
          }
        }
      }
    }
    inner_->act(env, g, stochastic, rngs);
    if (p_.observations) std::copy(true_obs_.begin(), true_obs_.end(), obs);
    if (p_.actions) perturb_actions(env, g, group, rngs);
  }

 private:
  void perturb_actions(VectorEnv& env, int g, const AgentGroup& group, std::vector<FastRandom>& rngs) const {
    const int64_t envs = env.num_envs(), agents = group.num_agents();
    if (group.action_space.is_discrete()) {
      const int64_t n = group.action_space.n();
      int32_t* actions = env.discrete_actions(g);
      const uint8_t* mask = group.has_action_mask ? env.group(g).action_mask.data() : nullptr;
      for (int64_t k = 0; k < envs; ++k) {
        for (int64_t i = 0; i < agents; ++i) {
          if (rngs[k].next_double() >= p_.rho) continue;
          const int64_t row = k * agents + i;
          actions[row] = uniform_legal_action(mask ? mask + row * n : nullptr, n, rngs[k]);
        }
      }
      return;
    }
    const int64_t dim = group.action_size();
    const auto& low = group.action_space.low();
    const auto& high = group.action_space.high();
    float* actions = env.box_actions(g);
    for (int64_t k = 0; k < envs; ++k) {
      for (int64_t i = 0; i < agents; ++i) {
        for (int64_t j = 0; j < dim; ++j) {
          float& a = actions[(k * agents + i) * dim + j];
          const double half = 0.5 * (static_cast<double>(high[j]) - low[j]);
          a = std::clamp(static_cast<float>(a + rngs[k].uniform(-p_.rho, p_.rho) * half), low[j], high[j]);
        }
      }
    }
  }

  std::shared_ptr<policy::Actor> inner_;
  Perturbation p_;
  std::vector<float> true_obs_;
};

// Whether each counted episode had a positive reward for some agent at some step (any_positive).
class PositiveRewardWatch final : public EvalObserver {
 public:
  explicit PositiveRewardWatch(int64_t episodes) : positive_(static_cast<size_t>(episodes), 0) {}
  void before_step(const VectorEnv&) override {}
  void after_step(const VectorEnv& env) override {
    const int64_t envs = env.num_envs();
    running_.resize(static_cast<size_t>(envs), 0);
    for (size_t g = 0; g < env.spec().groups.size(); ++g) {
      const auto& reward = env.group(static_cast<int>(g)).reward;
      const int64_t agents = env.spec().groups[g].num_agents();
      for (int64_t k = 0; k < envs; ++k) {
        for (int64_t i = 0; i < agents; ++i) running_[k] |= reward[k * agents + i] > 0.0;
      }
    }
    for (int64_t k = 0; k < envs; ++k) {
      if (!env.episode_ended()[k]) continue;
      const int64_t j = env.episode_number(k) - envs;  // the episode that just ended
      if (j < static_cast<int64_t>(positive_.size())) positive_[j] = running_[k];
      running_[k] = 0;
    }
  }
  const std::vector<uint8_t>& positive() const { return positive_; }

 private:
  std::vector<uint8_t> positive_, running_;
};

std::vector<bool> safe_episodes(const EnvSpec& spec, const EvalResult& r, SafetyRule rule,
                                const PositiveRewardWatch& watch) {
  std::vector<bool> safe(static_cast<size_t>(r.episodes), true);
  for (int64_t j = 0; j < r.episodes; ++j) {
    if (rule == SafetyRule::kEnv) {
      for (const std::string& m : spec.safety.unsafe_metrics) {
        if (r.metrics[static_cast<size_t>(spec.metric_index(m))][j] > 0.0) safe[j] = false;
      }
    } else if (rule == SafetyRule::kReturnPositive) {
      double team = 0.0;  // the sum of every agent's return: each group's mean times its agents
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        team += r.group_returns[g][j] * static_cast<double>(spec.groups[g].num_agents());
      }
      safe[j] = team > 0.0;
    } else {
      safe[j] = watch.positive()[j] != 0;
    }
  }
  return safe;
}

}  // namespace

int32_t uniform_legal_action(const uint8_t* legal, int64_t n, FastRandom& rng) {
  if (!legal) return static_cast<int32_t>(rng.integer_below(n));
  // Every agent has at least one legal action (the env contract).
  int64_t pick = rng.integer_below(std::max<int64_t>(1, std::count(legal, legal + n, uint8_t{1})));
  for (int64_t a = 0; a < n; ++a) {
    if (legal[a] && pick-- == 0) return static_cast<int32_t>(a);
  }
  return 0;
}

std::shared_ptr<policy::Actor> perturbed_actor(std::shared_ptr<policy::Actor> inner, const Perturbation& perturbation) {
  return std::make_shared<PerturbedActor>(std::move(inner), perturbation);
}

SafetyRule parse_safety_rule(const std::string& name) {
  if (name == "env") return SafetyRule::kEnv;
  if (name == "return_positive") return SafetyRule::kReturnPositive;
  if (name == "any_positive") return SafetyRule::kAnyPositive;
  throw InputError("--safe '" + name + "' is not one of env|return_positive|any_positive");
}

const char* safety_rule_name(SafetyRule rule) {
  switch (rule) {
    case SafetyRule::kEnv: return "env";
    case SafetyRule::kReturnPositive: return "return_positive";
    case SafetyRule::kAnyPositive: return "any_positive";
  }
  return "?";
}

std::pair<double, double> wilson_interval(int64_t successes, int64_t n) {
  const double z = 1.959963984540054, p = static_cast<double>(successes) / static_cast<double>(n);
  const double nn = static_cast<double>(n), denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  // Exactly 0 and 1 at the ends, where the formula's two terms cancel but for rounding.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == n ? 1.0 : std::min(1.0, centre + half)};
}

nlohmann::ordered_json robustness_report(const EnvFactory& factory,
                                         const std::function<std::vector<std::shared_ptr<policy::Actor>>()>& make_actors,
                                         const RobustnessOptions& options) {
  const EnvSpec& spec = factory.spec();
  if (options.rule == SafetyRule::kEnv && !spec.safety.defined()) {
    throw InputError(spec.name + " defines no safety rule (" + spec.safety.doc +
                     "); choose one of the reward-based readings: --safe return_positive or --safe any_positive");
  }
  if (!options.on.actions && !options.on.observations) {
    throw InputError("robustness: perturb actions, observations or both");
  }
  for (double rho : options.rhos) {
    if (!(rho >= 0.0 && rho <= 1.0)) throw InputError("--rho " + std::to_string(rho) + " is outside [0, 1]");
  }
  nlohmann::ordered_json report;
  report["env"] = spec.name;
  report["episodes"] = options.eval.episodes;
  report["seed"] = options.eval.seed;
  report["stochastic"] = options.eval.stochastic;
  report["on"] = options.on.actions && options.on.observations ? "both" : options.on.actions ? "actions" : "states";
  report["safety"] = {{"rule", safety_rule_name(options.rule)},
                      {"doc", options.rule == SafetyRule::kEnv ? spec.safety.doc
                              : options.rule == SafetyRule::kReturnPositive
                                  ? "the team's return (the sum of every agent's) above 0"
                                  : "some agent received a positive reward at some step"}};
  report["levels"] = nlohmann::ordered_json::array();
  for (double rho : options.rhos) {
    Perturbation p = options.on;
    p.rho = rho;
    std::vector<std::shared_ptr<policy::Actor>> actors;
    for (auto& actor : make_actors()) actors.push_back(perturbed_actor(std::move(actor), p));
    PositiveRewardWatch watch(options.eval.episodes);
    EvalOptions eval = options.eval;
    if (options.rule == SafetyRule::kAnyPositive) eval.observer = &watch;
    const EvalResult result = evaluate(factory, actors, eval);
    const std::vector<bool> safe = safe_episodes(spec, result, options.rule, watch);
    const auto safe_count = static_cast<int64_t>(std::count(safe.begin(), safe.end(), true));
    const auto [low, high] = wilson_interval(safe_count, result.episodes);
    const nlohmann::ordered_json figures = eval_report(spec, result, eval);
    report["levels"].push_back({{"rho", rho},
                                {"safe_rate", static_cast<double>(safe_count) / static_cast<double>(result.episodes)},
                                {"safe_ci95", {low, high}},
                                {"safe_episodes", safe_count},
                                {"groups", figures["groups"]},
                                {"metrics", figures["metrics"]}});
  }
  return report;
}

}  // namespace covey::eval
