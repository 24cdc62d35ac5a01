// `covey algos [--algo NAME]`: every algorithm with the keys it reads ([algo_params] and [model]),
// their defaults and sources.
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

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
      for (const auto& [section, defs] : {std::pair{"algo_params", &entry.params}, {"model", &entry.model_params}}) {
        for (const auto& p : *defs) {
          const std::string key = std::string("[") + section + "] " + p.name;
          std::printf("  %-36s %-8s default %-10s %s\n", key.c_str(), p.type_name().c_str(),
                      p.default_string().c_str(), p.doc.c_str());
        }
      }
    }
  });
}

}  // namespace covey::cli
