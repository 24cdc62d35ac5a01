// The action buffers of a VectorEnv (covey/env/vector_env.h): what the Python package's arrays
// become. `covey.vector`'s step() copies each group's numpy array into the buffer the C++ env
// reads (int32 [B, A] for a Discrete group, float32 [B, A, size] for a Box one), and NumPy can
// hand it any bits: out-of-range integers, NaN, infinities, denormals, huge values. The buffer's
// check in VectorEnv::step() is then the parser. The first byte picks the env (its defaults), the
// second the batch (1 to 3 envs) and the thread count (1 or 2); the rest is raw buffer contents,
// one whole step of every group at a time, up to 8 steps from the seeded start.
//
// Contract: a step either throws InputError and leaves every env and every output buffer as it
// was (only its own action buffers may have been clipped), or steps, and then every observation,
// reward and global state it wrote is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/vector_env.h"
#include "fuzz/fuzz_support.h"

namespace {

constexpr int kMaxSteps = 8;

// Bytes of one step of a group's actions for a batch of `num_envs` (4 per int32 or float32 value).
size_t group_step_bytes(const covey::AgentGroup& group, int64_t num_envs) {
  const size_t per_agent = group.action_space.is_discrete() ? 1 : static_cast<size_t>(group.action_size());
  return static_cast<size_t>(num_envs) * group.agents.size() * per_agent * 4;
}

// Bytes of one step of every group's actions.
size_t step_bytes(const covey::EnvSpec& spec, int64_t num_envs) {
  size_t n = 0;
  for (const auto& group : spec.groups) n += group_step_bytes(group, num_envs);
  return n;
}

// What a rejected step must leave as it was: the envs' states and the buffers learners read.
struct Outputs {
  nlohmann::json state;
  std::vector<std::vector<float>> obs;
  std::vector<std::vector<double>> reward;
  std::vector<std::vector<uint8_t>> flags;
  std::vector<float> global_state;
  bool operator==(const Outputs&) const = default;
};

Outputs outputs_of(const covey::VectorEnv& v) {
  Outputs o{v.save_state(), {}, {}, {}, v.state()};
  for (size_t g = 0; g < v.spec().groups.size(); ++g) {
    const auto& b = v.group(static_cast<int>(g));
    o.obs.push_back(b.obs);
    o.reward.push_back(b.reward);
    for (const auto* f : {&b.terminated, &b.truncated, &b.active, &b.acting, &b.action_mask}) o.flags.push_back(*f);
  }
  return o;
}

template <typename T>
void require_finite(const std::vector<T>& values, const std::string& what, const std::string& env) {
  for (const T x : values) {
    if (!std::isfinite(x)) covey::fuzz::contract_broken(env + ": an accepted step wrote a non-finite " + what);
  }
}

// One VectorEnv per (env, batch, threads), made on first use and reset before each input.
covey::VectorEnv& vector_env(size_t target, int64_t num_envs, int threads) {
  static std::map<std::tuple<size_t, int64_t, int>, std::unique_ptr<covey::VectorEnv>> made;
  auto& slot = made[{target, num_envs, threads}];
  if (!slot) slot = std::make_unique<covey::VectorEnv>(*covey::fuzz::env_targets()[target].factory, num_envs, 1, threads);
  return *slot;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto& targets = covey::fuzz::env_targets();
  if (covey::fuzz::writing_seeds()) {
    // Each env, one env on one thread, two steps of all-zero buffers (action 0, a Box's zeros).
    for (size_t i = 0; i < targets.size(); ++i) {
      const size_t n = step_bytes(targets[i].factory->spec(), 1);
      covey::fuzz::write_seed(targets[i].file_name + "-zeros", std::string{static_cast<char>(i), '\0'} + std::string(2 * n, '\0'));
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const size_t target = data[0] % covey::fuzz::env_targets().size();
  const std::string& name = covey::fuzz::env_targets()[target].name;
  const int64_t num_envs = 1 + data[1] % 3;
  const int threads = 1 + (data[1] / 3) % 2;
  covey::VectorEnv& v = vector_env(target, num_envs, threads);
  v.reset(1);
  const covey::EnvSpec& spec = v.spec();
  const size_t n = step_bytes(spec, num_envs);
  const uint8_t* in = data + 2;
  size_t left = size - 2;
  for (int step = 0; step < kMaxSteps && left >= n; ++step, in += n, left -= n) {
    const uint8_t* p = in;
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const auto& group = spec.groups[g];
      const size_t bytes = group_step_bytes(group, num_envs);
      if (group.action_space.is_discrete()) {
        std::memcpy(v.discrete_actions(static_cast<int>(g)), p, bytes);
      } else {
        std::memcpy(v.box_actions(static_cast<int>(g)), p, bytes);
      }
      p += bytes;
    }
    const Outputs before = outputs_of(v);
    try {
      v.step();
    } catch (const covey::InputError&) {
      if (!(outputs_of(v) == before)) covey::fuzz::contract_broken(name + ": a rejected step changed the envs or their outputs");
      return 0;
    }
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      require_finite(v.group(static_cast<int>(g)).obs, "observation", name);
      require_finite(v.group(static_cast<int>(g)).reward, "reward", name);
    }
    require_finite(v.state(), "global state", name);
  }
  return 0;
}
