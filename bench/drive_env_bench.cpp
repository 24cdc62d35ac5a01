// Google Benchmark for the drive envs: whole env steps (actions, 5 physics sub-steps with crash
// tests, localisation, line contacts, every vehicle's 72-beam lidar, rewards, respawns) with the
// vehicles kept on the road by a lane-keeping rule, so that the step carries the scenario's full
// count of vehicles, not the handful random actions leave (they drive off the road within a few
// steps). Counters: env-steps per second, and the mean number of active vehicles per step.
//
//   build/covey_bench --benchmark_filter=drive_env
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "covey/env/env.h"
#include "covey/env/registry.h"

namespace {

// Steers toward the lane's centre and along it from the observation's heading and lateral
// features (0.5 each when centred and aligned; above 0.5 the vehicle is right of the centre or
// turned right), at a gentle throttle that brakes above 30 km/h.
void drive_lane_keeping(const covey::GroupOutputs& g, int slots, int obs_size, float* actions) {
  for (int k = 0; k < slots; ++k) {
    const float* o = g.obs + static_cast<size_t>(k) * obs_size;
    // The bottleneck's ego block starts with 4 side-detector values and has no lateral feature.
    const bool bottleneck = obs_size == 96;
    const float heading = o[bottleneck ? 4 : 2], speed = o[bottleneck ? 5 : 3];
    const float lateral = bottleneck ? 0.5f : o[8];
    actions[2 * k] = 4.0f * (heading - 0.5f) + 1.5f * (lateral - 0.5f);
    actions[2 * k] = actions[2 * k] > 1 ? 1.0f : actions[2 * k] < -1 ? -1.0f : actions[2 * k];
    actions[2 * k + 1] = speed * 81.0f - 1.0f > 30.0f ? -0.2f : 0.3f;
  }
}

void drive_env_step(benchmark::State& state, const std::string& name) {
  const covey::EnvFactory factory(name, {});
  auto env = factory.make();
  covey::EnvOutputs out(env->spec());
  covey::EnvActions actions(env->spec());
  const int slots = static_cast<int>(env->spec().groups[0].num_agents());
  const int obs = static_cast<int>(env->spec().groups[0].obs_size());
  uint64_t seed = 0;
  env->reset(seed, out.slot);
  double active = 0;
  for (auto _ : state) {
    drive_lane_keeping(out.slot.groups[0], slots, obs, actions.box[0].data());
    env->step(actions.slot, out.slot);
    for (int k = 0; k < slots; ++k) active += out.groups[0].active[k];
    if (out.episode_end) env->reset(++seed, out.slot);
  }
  state.counters["env_steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["active_vehicles"] = active / static_cast<double>(state.iterations());
}

BENCHMARK_CAPTURE(drive_env_step, intersection, std::string("drive/intersection"))->MinTime(3.0);
BENCHMARK_CAPTURE(drive_env_step, roundabout, std::string("drive/roundabout"))->MinTime(3.0);
BENCHMARK_CAPTURE(drive_env_step, bottleneck, std::string("drive/bottleneck"))->MinTime(3.0);

}  // namespace
