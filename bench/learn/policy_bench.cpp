// A deployed policy's latency per act() call (covey/policy/policy.h; docs/deploy.md): MAPPO's
// network on mpe/simple_spread (3 agents, 18 observations, 5 actions, 64 hidden units), loaded
// from a policy file as a deployment loads it, acting greedily on one env (act_discrete) and on a
// batch of 256 envs (act). The weights are a fresh network's: the time does not depend on them.
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "covey/nn/actor_critic.h"
#include "covey/policy/policy.h"
#include "covey/policy/policy_file.h"

namespace {

const covey::policy::Policy& spread_policy() {
  static const covey::policy::Policy policy = [] {
    covey::nn::ActorCriticOptions o;
    o.num_agents = 3;
    o.obs_size = 18;
    o.state_size = 54;
    o.action_space = covey::Space::discrete(5);
    o.centralised_critic = true;
    torch::manual_seed(0);
    covey::nn::GroupActorCritic model(o);
    torch::serialize::OutputArchive network, archive;
    model->save(network);
    archive.write("model/agent", network);
    std::ostringstream bytes;
    archive.save_to(bytes);
    const nlohmann::json manifest = {
        {"env", "mpe/simple_spread"},
        {"env_params", {{"N", "3"}}},
        {"env_steps", 0},
        {"groups", {{{"name", "agent"}, {"policy", "learn"}, {"model", covey::nn::options_to_json(o)}}}}};
    const auto file = (std::filesystem::temp_directory_path() / "covey_policy_bench.covey").string();
    covey::policy::write_policy_file(file, manifest, bytes.str(), "benchmark");
    auto loaded = covey::policy::Policy::load(file);
    std::filesystem::remove(file);
    return loaded;
  }();
  return policy;
}

void BM_PolicyActOneEnv(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto& policy = spread_policy();
  torch::manual_seed(1);
  const auto obs = torch::randn({3 * 18});
  const std::span<const float> values(obs.data_ptr<float>(), 3 * 18);
  for (auto _ : state) benchmark::DoNotOptimize(policy.act_discrete(0, values));
}
BENCHMARK(BM_PolicyActOneEnv)->Unit(benchmark::kMicrosecond);

void BM_PolicyActBatch(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto& policy = spread_policy();
  torch::manual_seed(1);
  const auto obs = torch::randn({state.range(0), 3, 18});
  for (auto _ : state) benchmark::DoNotOptimize(policy.act(0, obs).data_ptr<int64_t>());
  state.counters["envs/s"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PolicyActBatch)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace
