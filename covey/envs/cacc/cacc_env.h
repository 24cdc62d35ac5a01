// cacc/catchup and cacc/slowdown: the CACC platoons of deeprl_network (platoon.h has the physics)
// as covey Envs.
//
// One group "vehicle" of n_vehicle agents (vehicle_0 follows the external leader, vehicle_i
// follows vehicle_{i-1}); Discrete(4) actions, the (alpha, beta) pairs (0,0), (0.5,0), (0,0.5),
// (0.5,0.5); each vehicle observes its own 5-tuple (the reference's `ma2c` observation: what its
// neighbours see reaches it through covey/comm, not through the env). The global state is every
// vehicle's 5-tuple in order. Each vehicle's reward is its own r_i: the evaluation variant, or
// with train_reward=true the training variant with the close-headway term (the reference trains
// on that and evaluates on the other). Spatial discounting over the chain is the learner's.
//
// Episodes: 600 steps of 0.1 s. After a collision the state stays frozen and every step pays
// -1000 per vehicle until t is a multiple of 60, where the episode ends terminated (the reference's
// `done`); reaching t = 600 without a collision ends it truncated.
//
// reset(seed) draws one uniform number: from FastRandom(seed), or with reference_seeding=true
// the reference's np.random.seed(seed); np.random.rand() (seeds above 2^32 - 1, which numpy
// rejects, use their low 32 bits), so seed s gives the reference's start for test seed s.
//
// Metrics, each over the episode so far: collision (1 if it collided), r_bar (the mean per-step
// global reward of the evaluation variant: the reference's per-episode R_bar), mean_headway_m
// (the followers' mean headway, vehicles 1..n-1, as the reference's avg_headway_m), mean_speed_mps
// and mean_abs_accel_mps2 (all vehicles); the means run over every recorded time point from t = 0,
// frozen ones included, as the reference's traffic log does.
//
// State JSON: {"headway_m":[n], "velocity_mps":[n], "accel_mps2":[n], "leader_velocity_mps":[601],
// "t", "collision", "episode_stats"}; the last three are optional (a recorded start is at t = 0,
// not collided, and its statistics start from it).
#pragma once

#include <vector>

#include "covey/env/registry.h"

namespace covey::cacc {

void register_envs(std::vector<EnvEntry>& into);

}  // namespace covey::cacc
