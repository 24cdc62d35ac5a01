// Throughput of a VectorEnv: the figure `covey bench env` and the demo print.
//
// A VectorEnvBench builds a VectorEnv of num_envs copies on `threads` threads and draws a few
// distinct batches of random valid actions before any clock starts; time(steps) then times
// `steps` calls of VectorEnv::step (validation and same-step auto-reset included), cycling
// through the prepared batches. Keeping the bench alive lets a caller interleave timed segments
// of two configurations (1 and 2 threads) so that drift in a shared machine's speed hits both
// alike. Copying a batch into the action buffers is
// inside the timing, as a runner writes actions each step. For groups with action masks the
// prepared action is replaced by a legal one from the current mask at each step, also timed.
#pragma once

#include <cstdint>
#include <memory>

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

class VectorEnvBench {
 public:
  // InputError when num_envs or threads is below 1.
  VectorEnvBench(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed);
  ~VectorEnvBench();
  // Steps `steps` times (>= 1) and reports the time; untimed warm-up is the same call, ignored.
  EnvBenchResult time(int64_t steps);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// What the machine gives `threads` threads right now: the same fixed compute loop (no memory
// traffic, no synchronisation) is timed on one thread, then on each of `threads` threads at
// once; the result is threads * t_one / t_all (2.0 on two free cores, 1.0 when the two threads
// share one). A shared or virtual machine's capacity drifts, so a thread-scaling figure means
// something only beside this baseline taken in the same run.
double parallel_capacity(int threads);

// The ceiling for stepping this env on `threads` threads right now: `threads` independent
// single-thread VectorEnvs of num_envs / threads copies each (nothing shared, no synchronisation),
// each built and stepped on its own thread, timed `steps` steps alone and then all at once;
// the result is threads * t_alone / t_together. Where this is below `threads` while
// parallel_capacity() is not, the cores compete for something a compute loop does not use
// (a shared core's execution units, cache, memory bandwidth), not for anything VectorEnv does.
double independent_copies_capacity(const EnvFactory& factory, int64_t num_envs, int threads, int64_t steps,
                                   uint64_t seed);

}  // namespace covey
