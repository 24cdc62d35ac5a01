#include "covey/train/policy_selector.h"

namespace covey::train {

PolicySelector::PolicySelector(const config::RunConfig& config)
    : selects_(config.train.get_choice("select_policy") == "best_validation"),
      metric_(config.train.get_text("select_metric")),
      goal_(config.train.get_choice("select_goal")),
      validation_from_(config.train.get_int("validation_seeds_from")),
      validation_step_(config.train.get_int("validation_seeds_step")),
      validation_episodes_(config.train.get_int("eval_episodes")) {}

bool PolicySelector::offer(const nlohmann::ordered_json& report, int64_t env_steps, const Evaluator& evaluator,
                           LoopState& state) const {
  if (!selects_) return false;
  const double score =
      metric_ == "return" ? evaluator.team_return(report) : report["metrics"][metric_]["mean"].get<double>();
  const bool better = goal_ == "max" ? score > state.best_score : score < state.best_score;
  if (state.best_steps >= 0 && !better) return false;
  state.best_score = score;
  state.best_steps = env_steps;
  return true;
}

nlohmann::ordered_json PolicySelector::chosen_report(nlohmann::ordered_json report, const std::string& checkpoint,
                                                     const LoopState& chosen) const {
  report["checkpoint"] = checkpoint;
  // The checkpoint's own record of when it was chosen, in case a resumed run's counters predate it.
  report["env_steps"] = chosen.best_steps;
  report["selected_by"] = {{"select_policy", "best_validation"},
                           {"select_metric", metric_},
                           {"select_goal", goal_},
                           {"validation_score", chosen.best_score},
                           {"validation_seeds_from", validation_from_},
                           {"validation_seeds_step", validation_step_},
                           {"validation_episodes", validation_episodes_},
                           {"last_policy_eval", "eval_last.json"}};
  return report;
}

}  // namespace covey::train
