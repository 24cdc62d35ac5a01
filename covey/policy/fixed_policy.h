// How a group that does not learn acts: `policy` as a config names it, "random", "noop",
// "scripted:<name>" (covey/env/scripted_policy.h; one registered for this env and group, else an
// InputError listing the valid names) or "checkpoint:<path>", a group trained in another run,
// loaded from its checkpoint or run directory (as covey eval reads one, Policy::load).
//
// A checkpoint policy acts greedily with the loaded network (the argmax, or the Box action the
// network gives), one forward over every env per step, the same whatever the rngs. The loaded run
// must have learned a group of this name with a feed-forward network that fits the env's group
// (its agents, observation size and action space); a recurrent network, a networked team, or a
// mismatch is an InputError naming the path and the group.
#pragma once

#include <memory>
#include <string>

#include "covey/env/scripted_policy.h"
#include "covey/env/spec.h"

namespace covey::policy {

std::shared_ptr<const ScriptedPolicy> make_fixed_policy(const std::string& policy, const std::string& env,
                                                        const AgentGroup& group);

}  // namespace covey::policy
