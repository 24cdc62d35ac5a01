// `covey bench env --env X [--param k=v ...] [--num-envs B] [--threads T] [--steps S] [--seed S]`:
// VectorEnv throughput (covey/env/env_bench.h) in env-steps/s and agent-steps/s. With T > 1 the
// same run also measures one thread and prints the speedup, so the ratio compares like with like.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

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
};

void print(const EnvBenchResult& r) {
  std::printf("threads %d: %.4g env-steps/s, %.4g agent-steps/s (%lld env-steps in %.3f s)\n", r.threads,
              r.env_steps_per_s(), r.agent_steps_per_s(), static_cast<long long>(r.env_steps), r.seconds);
}

void run(const BenchEnvOptions& options) {
  if (options.num_envs < 1) throw InputError("--num-envs must be at least 1, got " + std::to_string(options.num_envs));
  if (options.threads < 1) throw InputError("--threads must be at least 1, got " + std::to_string(options.threads));
  if (options.steps < 1) throw InputError("--steps must be at least 1, got " + std::to_string(options.steps));
  if (options.warmup < -1) throw InputError("--warmup must be at least 0, got " + std::to_string(options.warmup));
  const EnvFactory factory = make_factory(options.env);
  const int64_t warmup = options.warmup >= 0 ? options.warmup : std::max<int64_t>(10, options.steps / 10);
  std::printf("%s (%s): num-envs %lld, steps %lld (+%lld warm-up), seed %llu\n", factory.spec().name.c_str(),
              factory.params().describe().c_str(), static_cast<long long>(options.num_envs),
              static_cast<long long>(options.steps), static_cast<long long>(warmup),
              static_cast<unsigned long long>(options.seed));
  std::fflush(stdout);
  EnvBenchResult single;
  if (options.threads > 1) {
    single = bench_vector_env(factory, options.num_envs, 1, options.steps, options.seed, warmup);
    print(single);
    std::fflush(stdout);
  }
  const EnvBenchResult result =
      bench_vector_env(factory, options.num_envs, options.threads, options.steps, options.seed, warmup);
  print(result);
  if (options.threads > 1) {
    std::printf("speedup %d threads / 1 thread: %.2fx\n", options.threads,
                result.env_steps_per_s() / single.env_steps_per_s());
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  auto options = std::make_shared<BenchEnvOptions>();
  CLI::App* command = bench->add_subcommand(
      "env",
      "time VectorEnv::step (action validation and auto-reset included, random actions drawn before the "
      "clock starts) and print env-steps/s and agent-steps/s");
  add_env_options(command, options->env);
  command->add_option("--num-envs", options->num_envs, "env copies stepped together (B)")->capture_default_str();
  command->add_option("--threads", options->threads, "threads stepping them, the caller included; with more "
                                                     "than 1, one thread is measured too")
      ->capture_default_str();
  command->add_option("--steps", options->steps, "timed batch steps (each steps every env once)")
      ->capture_default_str();
  command->add_option("--warmup", options->warmup, "untimed batch steps first (default: steps / 10, at least 10)");
  command->add_option("--seed", options->seed, "root seed of the envs and the random actions")->capture_default_str();
  command->callback([options] { run(*options); });
}

}  // namespace covey::cli
