// `covey bench env --env X [--param k=v ...] [--num-envs B] [--threads T] [--steps S] [--seed S]`:
// VectorEnv throughput (covey/env/env_bench.h) in env-steps/s and agent-steps/s, as the median of
// --repeats timed segments (min and max beside it: a wide range says the machine was noisy). With
// T > 1 the same run also measures one thread, its segments interleaved with the T-thread ones,
// and prints the median of the pairwise speedups, so the ratio compares like with like.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/env/env_bench.h"

namespace covey::cli {

namespace {

struct BenchEnvOptions {
  EnvOptions env;
  int64_t num_envs = 256;
  int threads = 1;
  int64_t steps = 10'000;
  int64_t warmup = -1;  // -1: steps / 10, at least 10
  uint64_t seed = 0;
  int repeats = 5;
};

struct Series {
  std::vector<EnvBenchResult> runs;
  double median_rate() const { return median(rates()); }
  std::vector<double> rates() const {
    std::vector<double> r;
    for (const auto& run : runs) r.push_back(run.env_steps_per_s());
    return r;
  }
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

void print(const Series& series) {
  const auto rates = series.rates();
  const EnvBenchResult& first = series.runs.front();
  const double agents_per_env = static_cast<double>(first.agent_steps) / static_cast<double>(first.env_steps);
  const double median = series.median_rate();
  std::printf("threads %d: %.4g env-steps/s, %.4g agent-steps/s (median of %zu; min %.4g, max %.4g env-steps/s)\n",
              first.threads, median, median * agents_per_env, rates.size(),
              *std::min_element(rates.begin(), rates.end()), *std::max_element(rates.begin(), rates.end()));
}

void run(const BenchEnvOptions& options) {
  require_at_least("--num-envs", options.num_envs, 1);
  require_threads("--threads", options.threads);
  require_at_least("--steps", options.steps, 1);
  if (options.warmup != -1) require_at_least("--warmup", options.warmup, 0);
  require_at_least("--repeats", options.repeats, 1);
  const EnvFactory factory = make_factory(options.env);
  const int64_t warmup = options.warmup >= 0 ? options.warmup : std::max<int64_t>(10, options.steps / 10);
  std::printf("%s (%s): num-envs %lld, %d x %lld timed steps (+%lld warm-up), seed %llu\n", factory.spec().name.c_str(),
              factory.params().describe().c_str(), static_cast<long long>(options.num_envs), options.repeats,
              static_cast<long long>(options.steps), static_cast<long long>(warmup),
              static_cast<unsigned long long>(options.seed));
  std::fflush(stdout);
  std::unique_ptr<VectorEnvBench> single;
  if (options.threads > 1) single = std::make_unique<VectorEnvBench>(factory, options.num_envs, 1, options.seed);
  VectorEnvBench bench(factory, options.num_envs, options.threads, options.seed);
  if (single && warmup > 0) single->time(warmup);
  if (warmup > 0) bench.time(warmup);
  Series single_series, series;
  std::vector<double> speedups, capacities, ceilings;
  for (int r = 0; r < options.repeats; ++r) {
    if (single) single_series.runs.push_back(single->time(options.steps));
    series.runs.push_back(bench.time(options.steps));
    if (single) {
      speedups.push_back(series.runs.back().env_steps_per_s() / single_series.runs.back().env_steps_per_s());
      capacities.push_back(parallel_capacity(options.threads));
      ceilings.push_back(
          independent_copies_capacity(factory, options.num_envs, options.threads, options.steps, options.seed));
    }
  }
  if (single) print(single_series);
  print(series);
  if (single) {
    std::printf("speedup %d threads / 1 thread: %.2fx (median of %zu interleaved pairs)\n", options.threads,
                Series::median(speedups), speedups.size());
    std::printf("machine baseline, same run: %d threads of a pure compute loop give %.2fx one (median; %.2f..%.2f)\n",
                options.threads, Series::median(capacities), *std::min_element(capacities.begin(), capacities.end()),
                *std::max_element(capacities.begin(), capacities.end()));
    std::printf("ceiling, same run: %d independent copies of %lld envs, one per thread, give %.2fx one (median; "
                "%.2f..%.2f)\n",
                options.threads, static_cast<long long>(std::max<int64_t>(1, options.num_envs / options.threads)),
                Series::median(ceilings), *std::min_element(ceilings.begin(), ceilings.end()),
                *std::max_element(ceilings.begin(), ceilings.end()));
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  const auto [command, options] = add_command<BenchEnvOptions>(
      *bench, "env",
      "time VectorEnv::step (action validation and auto-reset included, random actions drawn before the "
      "clock starts) and print env-steps/s and agent-steps/s",
      run);
  add_env_options(command, options->env);
  command->add_option("--num-envs", options->num_envs, "env copies stepped together (B)")->capture_default_str();
  command->add_option("--threads", options->threads, "threads stepping them, the caller included; with more "
                                                     "than 1, one thread is measured too")
      ->capture_default_str();
  command->add_option("--steps", options->steps, "timed batch steps (each steps every env once)")
      ->capture_default_str();
  command->add_option("--warmup", options->warmup, "untimed batch steps first (default: steps / 10, at least 10)");
  command->add_option("--repeats", options->repeats, "timed segments per configuration; the median is reported")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "root seed of the envs and the random actions")
      ->check(non_negative_seed())->capture_default_str();
#ifdef COVEY_WITH_TORCH
  add_bench_train_command(*bench);
#endif
}

}  // namespace covey::cli
