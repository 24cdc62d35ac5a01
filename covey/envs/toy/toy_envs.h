// Toy envs whose optimum is known, for testing learners in seconds.
//
// toy/bandit — a one-step bandit for `agents` independent agents (group "agent"). Observation and
// state: [1]. Discrete: `arms` actions, arm best_arm pays 1, every other arm 0. With
// continuous_actions: Box(-1, 1, (1,)), reward -(a - 0.5)^2 (best: a = 0.5). Every episode is one
// step and ends terminated. Metric best_action: the fraction of agents that took the best action
// (within 0.1 of 0.5 for Box).
//
// toy/two_step — the cooperative two-step matrix game of Rashid et al. 2018 (QMIX, Fig. 3):
// two agents (group "agent"), observation and state the one-hot of the game state (3 values).
// Step 1 (state 0): no reward; agent_0's action 0 leads to state 1 ("2A"), action 1 to state 2
// ("2B"). Step 2: in 2A every joint action pays 7; in 2B the payoff is [[0, 1], [1, 8]] indexed
// by (agent_0, agent_1). Both agents receive the payoff; the episode ends terminated after step 2.
// Optimal return 8, the "safe" one 7. Metric optimal: 1 when the episode paid 8.
//
// toy/memory — a cue to remember: one agent, two steps, Discrete(2) actions. Step 1's
// observation shows a cue (a random bit: [1, 0, 0] or [0, 1, 0]); step 2's shows only [0, 0, 1].
// The step-1 action pays nothing; the step-2 action pays 1 when it names the cue. Only a policy
// that carries the cue across the step (a recurrent one) earns more than 0.5 on average. State:
// the observation plus the cue. Metric correct: 1 when the second action named the cue.
#pragma once

#include <vector>

#include "covey/env/registry.h"

namespace covey::toy {

void register_envs(std::vector<EnvEntry>& into);

}  // namespace covey::toy
