// Observation sharing over a channel, for any env: an env wrapper in the registry
// (covey/env/registry.h), so every env accepts the comm_* parameters below (framework parameters,
// like strict_actions), and with comm_topology other than "none" EnvFactory::make() wraps it so
// that each agent observes its own observation plus what it received from its neighbours:
//   [own obs (d), slot 1 (d), ..., slot K (d), mask (K)]
// where slot k holds what the k-th neighbour's observation became on the way (clipped, noised,
// delayed, dropped: covey/comm/channel.h) and mask k is 1 when the slot has a neighbour. The
// agent's own observation never crosses the channel, so it is never noised. Everything else
// (rewards, flags, global state, positions, metrics, the entity set) passes through unchanged:
// the global state a centralised critic reads stays clean, and entities stay the agent's own
// view. An inactive agent sends and receives nothing (its slots' masks are 0), so its
// observation stays all zero as the env contract asks. With Laplace noise and a clip bound two metrics are added: comm_epsilon_release (epsilon per release) and comm_epsilon_episode (the largest epsilon
// any agent has spent this episode, under basic composition).
//
// All of the env's agents share one channel, in global agent order, so every group must have the
// same observation size. The channel's generators are seeded from each reset's seed, so noise
// depends only on (run seed, env index, episode, link).
#pragma once

#include <memory>
#include <vector>

#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/params.h"
#include "covey/env/env.h"

namespace covey::comm {

// comm_topology (none, chain, all, adjacency, range), comm_adjacency, comm_hops, comm_range, comm_slots, comm_noise (none,
// laplace, gaussian), comm_noise_scale, comm_epsilon, comm_clip, comm_delay, comm_drop,
// comm_drop_fill (last, zeros).
std::vector<ParamDef> comm_params();
// The graph of comm_topology chain (none: the chain of comm_hops too), all or adjacency, for
// `agents` agents in the env's global order; InputError for range, whose graph moves, or a bad
// comm_adjacency.
Topology fixed_topology(const ParamValues& params, int agents);
// The channel the resolved comm_* parameters describe (learners' exchanges use it too).
ChannelConfig channel_config(const ParamValues& params);

// `env` itself when comm_topology is "none", else `env` wrapped. InputError (naming the
// parameter) when the configuration does not fit the env.
std::unique_ptr<Env> with_shared_observations(std::unique_ptr<Env> env, const ParamValues& params);

}  // namespace covey::comm
