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
  // Counters from 0 (next_eval and best_steps from -1, "never" and "none"), below 2^62 so that no
  // interval arithmetic on them can overflow; times from 0.
  auto integer = [&](const char* k, int64_t min = 0) {
    return json_integer_in(json_field(j, k, where), min, int64_t{1} << 62, where + "." + k);
  };
  auto real = [&](const char* k) { return json_number(json_field(j, k, where), where + "." + k); };
  auto seconds = [&](const char* k) {
    const double v = real(k);
    if (v < 0) throw InputError(where + "." + k + " = " + std::to_string(v) + " is negative");
    return v;
  };
  if (!j.is_object()) throw InputError(where + " must be an object");
  updates = integer("updates");
  episodes = integer("episodes");
  next_log = integer("next_log");
  next_eval = integer("next_eval", -1);
  next_checkpoint = integer("next_checkpoint");
  train_seconds = seconds("train_seconds");
  eval_seconds = seconds("eval_seconds");
  interval_start_steps = integer("interval_start_steps");
  interval_start_seconds = seconds("interval_start_seconds");
  stat_count = integer("stat_count");
  const auto& sums = json_field(j, "stat_sums", where);
  if (!sums.is_object()) throw InputError(where + ".stat_sums must be an object");
  stat_sums.clear();
  for (const auto& [k, v] : sums.items()) stat_sums[k] = json_number(v, where + ".stat_sums." + k);
  evaluated = json_bool(json_field(j, "evaluated", where), where + ".evaluated");
  // Checkpoints written before policy selection existed have neither key.
  best_steps = j.contains("best_steps") ? integer("best_steps", -1) : -1;
  best_score = j.contains("best_score") ? real("best_score") : 0;
}

int64_t next_boundary(int64_t next, int64_t env_steps, int64_t every) {
  if (next > env_steps) return next;
  return next + ((env_steps - next) / every + 1) * every;  // the first next + k * every past env_steps
}

}  // namespace covey::train
