// Scripted policies: how a group acts when it does not learn (the opponents, experts and rule-based
// sides of a task), written by hand against a VectorEnv, with no LibTorch.
//
// act() writes the group's actions for every env of the batch; env k draws its randomness from
// rngs[k % rngs.size()] (one generator for training; one per env, reseeded per episode, when
// evaluating, so an episode's draws do not depend on how many envs run). The learners see a
// scripted policy through covey/rl/actor.h's ScriptedActor.
//
// Built in, by name: "random" (uniform over the legal actions, or uniform in the Box) and "noop"
// (the first legal action, or the Box point nearest 0). An env family with rule-based sides adds
// its own implementations beside its world.
#pragma once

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

// The built-in policies' names, for help and validation: "noop", "random".
const std::vector<std::string>& scripted_policy_names();
// InputError naming the valid names for any other.
std::shared_ptr<const ScriptedPolicy> make_scripted_policy(const std::string& name);

}  // namespace covey
