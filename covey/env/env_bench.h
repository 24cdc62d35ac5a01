// Throughput of a VectorEnv: the figure `covey bench env` and the demo print.
//
// bench_vector_env() builds a VectorEnv of num_envs copies on `threads` threads, draws a few
// distinct batches of random valid actions before the clock starts, steps `warmup` times
// untimed, then times `steps` calls of VectorEnv::step (validation and same-step auto-reset
// included), cycling through the prepared batches. Copying a batch into the action buffers is
// inside the timing, as a runner writes actions each step. For groups with action masks the
// prepared action is replaced by a legal one from the current mask at each step, also timed.
#pragma once

#include <cstdint>

#include "covey/env/registry.h"

namespace covey {

struct EnvBenchResult {
  int64_t num_envs = 0;
  int threads = 0;
  int64_t steps = 0;       // timed VectorEnv steps
  int64_t env_steps = 0;   // steps * num_envs
  int64_t agent_steps = 0; // env_steps * agents per env
  double seconds = 0;
  double env_steps_per_s() const { return env_steps / seconds; }
  double agent_steps_per_s() const { return agent_steps / seconds; }
};

// InputError when num_envs, threads or steps is below 1 or warmup is negative.
EnvBenchResult bench_vector_env(const EnvFactory& factory, int64_t num_envs, int threads, int64_t steps,
                                uint64_t seed, int64_t warmup);

}  // namespace covey
