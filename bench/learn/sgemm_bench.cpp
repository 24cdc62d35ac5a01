// sgemm through LibTorch (OpenBLAS behind it, as the Makefile requires) at the shapes of MAPPO's
// minibatches on mpe/simple_spread (1,200 rows; observation 18, critic input 57, hidden 64, 5
// actions, 1 value) and at a large size: the arithmetic ceiling a learner's GFLOP/s compares with
// (docs/results/performance.md). Arguments: m, k, n (an [m, k] x [k, n] product), LibTorch threads.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

namespace {

void BM_Sgemm(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  torch::set_num_threads(static_cast<int>(state.range(3)));
  torch::manual_seed(0);
  const auto a = torch::randn({m, k}), b = torch::randn({k, n});
  auto out = torch::empty({m, n});
  for (auto _ : state) {
    torch::mm_out(out, a, b);
    benchmark::DoNotOptimize(out.data_ptr<float>());
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2e-9 * static_cast<double>(m * k * n), benchmark::Counter::kIsIterationInvariantRate);
}

void Shapes(benchmark::internal::Benchmark* b) {
  for (int64_t threads : {1, 2}) {
    for (const auto& [m, k, n] : std::vector<std::array<int64_t, 3>>{
             {1200, 18, 64}, {1200, 57, 64}, {1200, 64, 64}, {1200, 64, 5}, {1200, 64, 1}, {1024, 1024, 1024}}) {
      b->Args({m, k, n, threads});
    }
  }
}

BENCHMARK(BM_Sgemm)->Apply(Shapes)->ArgNames({"m", "k", "n", "threads"})->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
