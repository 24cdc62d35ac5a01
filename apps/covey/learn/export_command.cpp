// `covey export RUN_DIR --out FILE`: a trained team as one policy file (covey/policy/policy_file.h)
// that a deployment loads with covey::policy::Policy::load(FILE), without the run directory.
// RUN_DIR may be a run (its checkpoints/best/, else its newest checkpoint) or a checkpoint.
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/policy/policy.h"

namespace covey::cli {

namespace {

struct ExportOptions {
  std::string run, out;
};

void run(const ExportOptions& o) {
  if (std::filesystem::is_directory(o.out)) throw InputError("--out " + o.out + " is a directory; name a file");
  // On the CPU, so that the file loads on any machine.
  const auto policy = policy::Policy::load(o.run, torch::kCPU);
  policy.save(o.out);
  const auto bytes = std::filesystem::file_size(o.out);
  std::printf("exported %s (env %s, %lld env-steps) to %s (%llu bytes)\n", policy.checkpoint().c_str(),
              policy.env_name().c_str(), static_cast<long long>(policy.env_steps()), o.out.c_str(),
              static_cast<unsigned long long>(bytes));
}

}  // namespace

void add_export_command(CLI::App& app) {
  const auto [command, options] = add_command<ExportOptions>(
      app, "export", "write a trained team as one policy file that covey::policy::Policy loads", run);
  command->add_option("run", options->run, "run directory or checkpoint directory")->required();
  command->add_option("--out", options->out, "the policy file to write (conventionally NAME.covey)")->required();
}

}  // namespace covey::cli
