// Safety robustness: how often a team keeps its episodes safe while its actions or its
// observations are perturbed (the maritime rescue study's SR, for every env and every policy).
//
// A perturbation of relative size rho is drawn anew at every step, for every agent of every group,
// and only at evaluation (docs/robustness.md says why each choice):
//   actions, Box:      a + delta, delta ~ U[-rho r, rho r] per dimension with r half the dimension's
//                      range, then clipped to the Box;
//   actions, Discrete: with probability rho, a uniformly random legal action instead;
//   observations:      o + delta, delta ~ U[-rho s, rho s] per element with s the element's scale
//                      (AgentGroup::obs_scale); the envs' true state moves on unperturbed.
// The draws come from each episode's own generator (the evaluation's per-episode stream), so an
// episode is the same whatever the batch size, and rho = 0 is covey eval exactly.
//
// An episode is safe by the env's rule (EnvSpec::safety: every unsafe metric 0 at its end), or by
// one of the study's reward-based readings: return_positive (the team's return, the sum of every
// agent's, above 0: its Mean Reward formulas (a) and (b)) or any_positive (some agent received a
// positive reward at some step: formula (c)). SR(rho) = safe episodes / episodes, with its Wilson
// 95% interval.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/registry.h"
#include "covey/eval/evaluate.h"
#include "covey/policy/actor.h"

namespace covey::eval {

struct Perturbation {
  double rho = 0.0;
  bool actions = true;
  bool observations = false;
};

// `inner` acting through the perturbation.
std::shared_ptr<policy::Actor> perturbed_actor(std::shared_ptr<policy::Actor> inner, const Perturbation& perturbation);

// A uniform draw among the n actions whose `legal` entry is 1 (all n when legal is null), from
// rng: a perturbed Discrete action.
int32_t uniform_legal_action(const uint8_t* legal, int64_t n, FastRandom& rng);

enum class SafetyRule { kEnv, kReturnPositive, kAnyPositive };
// "env" | "return_positive" | "any_positive"; InputError otherwise.
SafetyRule parse_safety_rule(const std::string& name);
const char* safety_rule_name(SafetyRule rule);

// The Wilson score interval at 95% of `successes` out of `n` (n >= 1).
std::pair<double, double> wilson_interval(int64_t successes, int64_t n);

struct RobustnessOptions {
  std::vector<double> rhos = {0.0, 0.1, 0.2, 0.5};
  Perturbation on;  // which parts are perturbed; its rho is each of rhos in turn
  SafetyRule rule = SafetyRule::kEnv;
  EvalOptions eval;
};

// One evaluation per rho (every one over the same episode seeds), each with fresh actors from
// make_actors. InputError when the rule is kEnv and the env has none (naming the env and the
// alternatives), or a rho is outside [0, 1]. The report: {"env", "episodes", "seed", "on",
// "safety": {"rule", "doc"}, "levels": [{"rho", "safe_rate", "safe_ci95", "safe_episodes",
// "groups": {g: {return_mean, return_std, return_ci95}}, "metrics": {m: {mean, std, ci95}}}]}.
nlohmann::ordered_json robustness_report(const EnvFactory& factory,
                                         const std::function<std::vector<std::shared_ptr<policy::Actor>>()>& make_actors,
                                         const RobustnessOptions& options);

}  // namespace covey::eval
