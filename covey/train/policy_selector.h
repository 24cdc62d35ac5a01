// PolicySelector: which policy a run hands on, under train.select_policy.
//
// With "last" it chooses nothing: eval.json scores the last policy. With "best_validation" every
// evaluation during training is a candidate (the loop evaluates the last policy too): offer()
// scores it by train.select_metric ("return", the team return, or an env metric) and keeps it
// when it beats every earlier one in the direction of train.select_goal; the loop then writes it
// as checkpoints/best/. The best so far lives in LoopState, so a resumed run keeps the choice.
// At the end, chosen_report() turns the final evaluation of checkpoints/best/ into eval.json's
// report: the env-step it was chosen at and "selected_by", how.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/config/run_config.h"
#include "covey/train/evaluator.h"
#include "covey/train/loop_state.h"

namespace covey::train {

class PolicySelector {
 public:
  explicit PolicySelector(const config::RunConfig& config);

  bool selects() const { return selects_; }  // select_policy = "best_validation"
  // A policy has been chosen (none is before the first evaluation).
  bool has_choice(const LoopState& state) const { return selects_ && state.best_steps >= 0; }

  // The evaluation at env-step `env_steps`; true when it is the new best (recorded in state).
  bool offer(const nlohmann::ordered_json& report, int64_t env_steps, const Evaluator& evaluator,
             LoopState& state) const;

  // report: the final evaluation of the chosen checkpoint; chosen: the loop state that checkpoint
  // recorded when it was written.
  nlohmann::ordered_json chosen_report(nlohmann::ordered_json report, const std::string& checkpoint,
                                       const LoopState& chosen) const;

 private:
  bool selects_;
  std::string metric_, goal_;
  int64_t validation_from_, validation_step_, validation_episodes_;
};

}  // namespace covey::train
