// `covey algos [--algo NAME]`: every algorithm with its hyperparameters, defaults and sources.
#include <cstdio>
#include <memory>

#include "apps/covey/commands.h"
#include "covey/algos/registry.h"

namespace covey::cli {

void add_algos_command(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand("algos", "list the algorithms with their hyperparameters and defaults");
  command->add_option("--algo", *name, "show only this algorithm");
  command->callback([name] {
    for (const auto& entry : algos::algorithm_registry()) {
      if (!name->empty() && entry.name != algos::find_algorithm(*name).name) continue;
      std::printf("%s: %s\n", entry.name.c_str(), entry.summary.c_str());
      for (const auto& p : entry.params) {
        std::printf("  %-22s %-8s default %-10s %s\n", p.name.c_str(), p.type_name().c_str(),
                    p.default_string().c_str(), p.doc.c_str());
      }
    }
  });
}

}  // namespace covey::cli
