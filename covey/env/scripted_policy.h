// Scripted policies: how a group acts when it does not learn (the opponents, experts and rule-based
// sides of a task), written by hand against a VectorEnv, with no LibTorch.
//
// act() writes the group's actions for every env of the batch; env k draws its randomness from
// rngs[k % rngs.size()] (one generator for training; one per env, reseeded per episode, when
// evaluating, so an episode's draws do not depend on how many envs run). The learners see a
// scripted policy through covey/policy/actor.h's ScriptedActor.
//
// Built in, by name: "random" (uniform over the legal actions, or uniform in the Box) and "noop"
// (the first legal action, or the Box point nearest 0). An env family with rule-based sides adds
// its own beside its world and registers them (ScriptedPolicyRegistrar), each for one group of one
// env: a config then names it `policy = "scripted:<name>"`.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "covey/core/random.h"
#include "covey/env/vector_env.h"

namespace covey {

class ScriptedPolicy {
 public:
  virtual ~ScriptedPolicy() = default;
  virtual const std::string& name() const = 0;
  virtual void act(VectorEnv& env, int group, std::span<FastRandom> rngs) const = 0;
};

// A family's scripted policy: `name` (what follows "scripted:"), what it does, and the env and
// group it acts for.
struct ScriptedPolicyEntry {
  std::string name, summary, env, group;
  std::function<std::shared_ptr<const ScriptedPolicy>()> make;
};
// Adds a family's scripted policies; like EnvRegistrar, defined at namespace scope in the family's
// own source. A name registered twice is a std::logic_error while the program starts.
class ScriptedPolicyRegistrar {
 public:
  explicit ScriptedPolicyRegistrar(std::vector<ScriptedPolicyEntry> entries);
};
const std::vector<ScriptedPolicyEntry>& scripted_policy_registry();  // sorted by name

// The names a group of an env may act by, for help and validation: "noop", "random", then
// "scripted:<name>" for every registered policy of that env and group.
std::vector<std::string> scripted_policy_names(const std::string& env, const std::string& group);
// InputError naming the valid names for any other (a "scripted:" name must be registered; which
// env and group it fits is the config's check, through scripted_policy_names).
std::shared_ptr<const ScriptedPolicy> make_scripted_policy(const std::string& name);

}  // namespace covey
