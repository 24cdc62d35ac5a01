// Episode replays: evaluation episodes recorded step by step, for covey render's page.
//
// record_replay() runs evaluate() with the options given, so episode j of a replay is episode j
// of `covey eval` with the same options (the same start, the same actions, the same return), and
// records each counted episode as JSON:
//   "episode": j,
//   "frames":  T + 1 of Env::frame(): after the reset, then after each step; the last one is the
//              world as the episode-ending step left it,
//   "actions": T steps, each one entry per agent (the order of "agents" below): an integer for a
//              Discrete group, the array of numbers (clipped into the bounds) for a Box group,
//   "rewards": T steps, each the agents' rewards,
//   "active":  T steps, each the agents' active flags after the step (0/1),
//   "metrics": T steps, each the episode metrics so far (spec order),
//   "returns": {group: the group's return} (eval's definition, kReturnDefinition).
// and, once: "agents" [{"name", "group"}] (group by group, each group's agents in order),
// "metric_names". The agents are in global agent order, which is group by group.
//
// The last frame: VectorEnv resets an env within the step that ends its episode, so the recorder
// keeps each env's saved state from before every step and, when a step ends the episode, takes
// that step again on a second env loaded with the state (a loaded state carries on the same
// episode: Env's contract), whose frame is the one the episode ended on.
#pragma once

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/registry.h"
#include "covey/eval/evaluate.h"
#include "covey/policy/actor.h"

namespace covey::eval {

struct Replay {
  nlohmann::json agents;        // [{"name", "group"}]
  nlohmann::json metric_names;  // [names]
  nlohmann::json episodes;      // [episode objects], in episode order
  EvalResult result;            // evaluate()'s, for the same episodes
};

Replay record_replay(const EnvFactory& factory, const std::vector<std::shared_ptr<policy::Actor>>& actors,
                     EvalOptions options);

}  // namespace covey::eval
