// `covey algos [--algo NAME]`: every algorithm with the keys it reads ([algo_params] and [model]),
// their defaults and sources.
#include <cstdio>
#include <string>
#include <utility>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/algos/registry.h"

namespace covey::cli {

namespace {

struct AlgosOptions {
  std::string algo;  // empty: every algorithm
};

void run(const AlgosOptions& o) {
  for (const auto& entry : algos::algorithm_registry()) {
    if (!o.algo.empty() && entry.name != algos::find_algorithm(o.algo).name) continue;
    std::printf("%s: %s\n", entry.name.c_str(), entry.summary.c_str());
    for (const auto& [section, defs] : {std::pair{"algo_params", &entry.params}, {"model", &entry.model_params}}) {
      for (const auto& p : *defs) {
        const std::string key = std::string("[") + section + "] " + p.name;
        std::printf("  %-36s %-8s default %-10s %s\n", key.c_str(), p.type_name().c_str(),
                    p.default_string().c_str(), p.doc.c_str());
      }
    }
  }
}

}  // namespace

void add_algos_command(CLI::App& app) {
  const auto [command, options] =
      add_command<AlgosOptions>(app, "algos", "list the algorithms with their hyperparameters and defaults", run);
  command->add_option("--algo", options->algo, "show only this algorithm");
}

}  // namespace covey::cli
