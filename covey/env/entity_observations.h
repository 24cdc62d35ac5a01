// Entity observations, for any env with entity sets: an env wrapper in the registry
// (covey/env/registry.h), so every env accepts the framework parameter `observation`. With
// observation = "entities", each group that has an entity set (spec.h, EntitySpec) observes that
// set instead of its flat observation, packed as obs_shape [E, F + 2]: entity slot j's row is its
// F features, its mask bit (1 visible, 0 not) and its kind (the index into the spec's kinds, as a
// float). A masked slot's row is all zero, so an inactive agent's observation is zero, as the env
// contract asks. A set encoder (covey/nn/set_encoder.h) reads this form; everything that stores
// or passes observations (rollouts, replay, evaluation, deployment) carries it unchanged.
//
// Groups without an entity set keep their flat observation; an env none of whose groups has one
// is an InputError naming the env. Everything else (rewards, flags, state, positions, metrics,
// action masks, the entity buffers themselves, saved states) passes through: the wrapper holds no
// state of its own, so a state saved with or without it loads into either. The wrapper sits
// inside observation sharing, so neighbours receive the packed set.
#pragma once

#include <memory>
#include <vector>

#include "covey/core/params.h"
#include "covey/env/env.h"

namespace covey {

// The packed row's two columns after an entity's features.
inline constexpr int64_t kEntityMaskColumn = 0, kEntityKindColumn = 1, kEntityExtraColumns = 2;

std::vector<ParamDef> entity_observation_params();  // observation (flat, entities)

// `env` itself with observation = "flat", else wrapped.
std::unique_ptr<Env> with_entity_observations(std::unique_ptr<Env> env, const ParamValues& params);

}  // namespace covey
