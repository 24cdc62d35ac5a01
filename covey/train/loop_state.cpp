#include "covey/train/loop_state.h"

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::train {

LoopState LoopState::starting(int64_t log_every, int64_t eval_every, int64_t checkpoint_every) {
  LoopState state;
  state.next_log = log_every;
  state.next_eval = eval_every > 0 ? eval_every : -1;
  state.next_checkpoint = checkpoint_every;
  return state;
}

nlohmann::json LoopState::to_json() const {
  return {{"best_score", best_score},
          {"best_steps", best_steps},
          {"updates", updates},
          {"episodes", episodes},
          {"next_log", next_log},
          {"next_eval", next_eval},
          {"next_checkpoint", next_checkpoint},
          {"train_seconds", train_seconds},
          {"eval_seconds", eval_seconds},
          {"interval_start_steps", interval_start_steps},
          {"interval_start_seconds", interval_start_seconds},
          {"stat_sums", stat_sums},
          {"stat_count", stat_count},
          {"evaluated", evaluated}};
}

void LoopState::from_json(const nlohmann::json& j, const std::string& where) {
  auto integer = [&](const char* k) { return json_integer(json_field(j, k, where), where + "." + k); };
  auto real = [&](const char* k) { return json_number(json_field(j, k, where), where + "." + k); };
  updates = integer("updates");
  episodes = integer("episodes");
  next_log = integer("next_log");
  next_eval = integer("next_eval");
  next_checkpoint = integer("next_checkpoint");
  train_seconds = real("train_seconds");
  eval_seconds = real("eval_seconds");
  interval_start_steps = integer("interval_start_steps");
  interval_start_seconds = real("interval_start_seconds");
  stat_count = integer("stat_count");
  const auto& sums = json_field(j, "stat_sums", where);
  if (!sums.is_object()) throw InputError(where + ".stat_sums must be an object");
  stat_sums.clear();
  for (const auto& [k, v] : sums.items()) stat_sums[k] = json_number(v, where + ".stat_sums." + k);
  evaluated = json_bool(json_field(j, "evaluated", where), where + ".evaluated");
  // Checkpoints written before policy selection existed have neither key.
  best_steps = j.contains("best_steps") ? integer("best_steps") : -1;
  best_score = j.contains("best_score") ? real("best_score") : 0;
}

int64_t next_boundary(int64_t next, int64_t env_steps, int64_t every) {
  while (next <= env_steps) next += every;
  return next;
}

}  // namespace covey::train
