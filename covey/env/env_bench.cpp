#include "covey/env/env_bench.h"

#include <algorithm>
#include <barrier>
#include <exception>
#include <thread>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstring>
#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/core/random.h"
#include "covey/core/thread_pool.h"
#include "covey/env/vector_env.h"

namespace covey {

// One group's prepared action batches. (Outside the anonymous namespace: VectorEnvBench::State
// holds them, and a unity build would otherwise give State a field of internal linkage.)
struct VectorEnvBenchActions {
  std::vector<std::vector<int32_t>> discrete;  // [batch][B * agents]
  std::vector<std::vector<float>> box;         // [batch][B * agents * dim]
};

namespace {

// Enough distinct batches that a step never sees the same actions as the one before, few enough
// to stay in cache.
constexpr int kActionBatches = 8;

std::vector<VectorEnvBenchActions> prepare_actions(const EnvSpec& spec, int64_t num_envs, uint64_t seed) {
  FastRandom random(derive_seed(seed, 0xBE4C));
  std::vector<VectorEnvBenchActions> groups(spec.groups.size());
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    const Space& space = group.action_space;
    const int64_t count = num_envs * group.num_agents() * group.action_size();
    for (int i = 0; i < kActionBatches; ++i) {
      if (space.is_discrete()) {
        std::vector<int32_t> batch(count);
        for (auto& a : batch) a = static_cast<int32_t>(random.integer_below(space.n()));
        groups[g].discrete.push_back(std::move(batch));
      } else {
        std::vector<float> batch(count);
        const int64_t dim = group.action_size();
        for (int64_t j = 0; j < count; ++j) {
          const int64_t d = j % dim;
          batch[j] = static_cast<float>(random.uniform(space.low()[d], space.high()[d]));
        }
        groups[g].box.push_back(std::move(batch));
      }
    }
  }
  return groups;
}

// Writes prepared batch i into the env's action buffers.
void load_actions(VectorEnv& venv, const std::vector<VectorEnvBenchActions>& prepared, int i) {
  const EnvSpec& spec = venv.spec();
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    if (group.action_space.is_discrete()) {
      const auto& batch = prepared[g].discrete[i];
      int32_t* actions = venv.discrete_actions(static_cast<int>(g));
      std::memcpy(actions, batch.data(), batch.size() * sizeof(int32_t));
      if (group.has_action_mask) {
        // Replace an illegal action by the next legal one (cyclically) in the current mask.
        const int64_t n = group.action_space.n();
        const uint8_t* mask = venv.group(static_cast<int>(g)).action_mask.data();
        for (size_t j = 0; j < batch.size(); ++j) {
          const uint8_t* m = mask + j * n;
          for (int64_t step = 0; step < n && !m[actions[j]]; ++step) actions[j] = static_cast<int32_t>((actions[j] + 1) % n);
        }
      }
    } else {
      const auto& batch = prepared[g].box[i];
      std::memcpy(venv.box_actions(static_cast<int>(g)), batch.data(), batch.size() * sizeof(float));
    }
  }
}

}  // namespace

struct VectorEnvBench::State {
  State(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed)
      : venv(factory, num_envs, seed, threads), prepared(prepare_actions(venv.spec(), num_envs, seed)) {}
  VectorEnv venv;
  std::vector<VectorEnvBenchActions> prepared;
  int64_t next_batch = 0;
};

VectorEnvBench::VectorEnvBench(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed) {
  if (num_envs < 1) throw InputError("num-envs must be at least 1, got " + std::to_string(num_envs));
  if (threads < 1) throw InputError("threads must be at least 1, got " + std::to_string(threads));
  state_ = std::make_unique<State>(factory, num_envs, threads, seed);
}

VectorEnvBench::~VectorEnvBench() = default;

EnvBenchResult VectorEnvBench::time(int64_t steps) {
  if (steps < 1) throw InputError("steps must be at least 1, got " + std::to_string(steps));
  VectorEnv& venv = state_->venv;
  const auto start = std::chrono::steady_clock::now();
  for (int64_t s = 0; s < steps; ++s) {
    load_actions(venv, state_->prepared, static_cast<int>(state_->next_batch++ % kActionBatches));
    venv.step();
  }
  const auto stop = std::chrono::steady_clock::now();
  EnvBenchResult result;
  result.num_envs = venv.num_envs();
  result.threads = venv.num_threads();
  result.steps = steps;
  result.env_steps = steps * venv.num_envs();
  result.agent_steps = result.env_steps * venv.spec().num_agents();
  result.seconds = std::max(std::chrono::duration<double>(stop - start).count(), 1e-9);
  return result;
}

namespace {

// About 10 ms of scalar libm work on one core; the result is returned so it is not optimised away.
double compute_loop() {
  double sum = 0;
  for (int i = 1; i <= 400'000; ++i) sum += std::log1p(std::exp(-1.0 / i));
  return sum;
}

double seconds_of(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

double parallel_capacity(int threads) {
  if (threads < 1) throw InputError("threads must be at least 1, got " + std::to_string(threads));
  ThreadPool pool(threads);
  std::vector<double> sums(threads, 0.0);
  const double one = seconds_of([&] { sums[0] = compute_loop(); });
  const double all = seconds_of([&] {
    pool.run(threads, [&](int64_t begin, int64_t end) {
      for (int64_t t = begin; t < end; ++t) sums[t] = compute_loop();
    });
  });
  volatile double keep = 0;
  for (double v : sums) keep = keep + v;
  return threads * one / std::max(all, 1e-9);
}

double independent_copies_capacity(const EnvFactory& factory, int64_t num_envs, int threads, int64_t steps,
                                   uint64_t seed) {
  if (threads < 1) throw InputError("threads must be at least 1, got " + std::to_string(threads));
  if (steps < 1) throw InputError("steps must be at least 1, got " + std::to_string(steps));
  const int64_t per_thread = std::max<int64_t>(1, num_envs / threads);
  double alone = 0;
  std::vector<double> together(threads, 0.0);
  std::vector<std::exception_ptr> errors(threads);
  std::barrier sync(threads);
  auto body = [&](int t) {
    std::unique_ptr<VectorEnvBench> bench;
    try {
      bench = std::make_unique<VectorEnvBench>(factory, per_thread, 1, derive_seed(seed, static_cast<uint64_t>(t)));
      bench->time(std::max<int64_t>(1, steps / 10));  // warm-up
    } catch (...) {
      errors[t] = std::current_exception();
    }
    sync.arrive_and_wait();
    if (t == 0 && bench) alone = bench->time(steps).seconds;
    sync.arrive_and_wait();
    if (bench) together[t] = bench->time(steps).seconds;
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(body, t);
  body(0);
  for (auto& w : workers) w.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return threads * alone / std::max(*std::max_element(together.begin(), together.end()), 1e-9);
}

}  // namespace covey
