// Google Benchmark programs for the MPE hot path: one env's step alone, and a VectorEnv batch
// step (B=256, one thread, auto-reset included) for simple_spread and simple_tag. Items are
// env-steps, so items_per_second compares directly with `covey bench env`.
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "covey/core/random.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"

namespace {

constexpr int kBatches = 8;

// Random discrete actions for `agents` agents of `n` choices, kBatches distinct batches.
std::vector<std::vector<int32_t>> random_actions(const covey::AgentGroup& group, int64_t count, uint64_t seed) {
  covey::FastRandom random(seed);
  std::vector<std::vector<int32_t>> batches(kBatches, std::vector<int32_t>(count));
  for (auto& b : batches) {
    for (auto& a : b) a = static_cast<int32_t>(random.integer_below(group.action_space.n()));
  }
  return batches;
}

void single_env_step(benchmark::State& state, const char* name) {
  const covey::EnvFactory factory(name, {});
  auto env = factory.make();
  const covey::EnvSpec& spec = env->spec();
  covey::EnvOutputs out(spec);
  std::vector<std::vector<std::vector<int32_t>>> actions;  // [group][batch][agents]
  covey::ActionSlot slot(spec.groups.size());
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    actions.push_back(random_actions(spec.groups[g], spec.groups[g].num_agents(), g + 1));
  }
  env->reset(1, out.slot);
  int64_t i = 0;
  for (auto _ : state) {
    for (size_t g = 0; g < spec.groups.size(); ++g) slot[g].discrete = actions[g][i % kBatches].data();
    env->step(slot, out.slot);
    if (out.episode_end) env->reset(static_cast<uint64_t>(i), out.slot);
    benchmark::DoNotOptimize(out.groups[0].obs.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}

void vector_env_step(benchmark::State& state, const char* name) {
  const int64_t num_envs = 256;
  const covey::EnvFactory factory(name, {});
  covey::VectorEnv venv(factory, num_envs, 1, 1);
  const covey::EnvSpec& spec = venv.spec();
  std::vector<std::vector<std::vector<int32_t>>> actions;  // [group][batch][B * agents]
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    actions.push_back(random_actions(spec.groups[g], num_envs * spec.groups[g].num_agents(), g + 1));
  }
  int64_t i = 0;
  for (auto _ : state) {
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const auto& a = actions[g][i % kBatches];
      std::memcpy(venv.discrete_actions(static_cast<int>(g)), a.data(), a.size() * sizeof(int32_t));
    }
    venv.step();
    benchmark::DoNotOptimize(venv.group(0).obs.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations() * num_envs);
}

BENCHMARK_CAPTURE(single_env_step, simple_spread, "mpe/simple_spread");
BENCHMARK_CAPTURE(single_env_step, simple_tag, "mpe/simple_tag");
BENCHMARK_CAPTURE(vector_env_step, simple_spread, "mpe/simple_spread");
BENCHMARK_CAPTURE(vector_env_step, simple_tag, "mpe/simple_tag");

}  // namespace

BENCHMARK_MAIN();
