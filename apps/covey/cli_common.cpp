#include "apps/covey/cli_common.h"

#include <map>

#include "covey/core/params.h"

namespace covey::cli {

void add_env_options(CLI::App* command, EnvOptions& options, bool required) {
  auto* env = command->add_option("--env", options.env, "environment name (see `covey envs`)")->type_name("NAME");
  if (required) env->required();
  command->add_option("--param", options.params,
                      "environment parameter as key=value (repeatable; see `covey envs`)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

EnvFactory make_factory(const EnvOptions& options) {
  std::map<std::string, std::string> given;
  for (const std::string& assignment : options.params) parse_param_assignment(assignment, given);
  return EnvFactory(options.env, given);
}

CLI::Validator non_negative_seed() {
  return CLI::Validator(
      [](std::string& text) {
        const auto first = text.find_first_not_of(" \t");
        if (first != std::string::npos && text[first] == '-') return "must be a non-negative integer, got " + text;
        return std::string();
      },
      "SEED >= 0");
}

}  // namespace covey::cli
