#include "apps/covey/cli_common.h"

#include <map>

#include "covey/core/error.h"
#include "covey/core/params.h"

namespace covey::cli {

void add_env_options(CLI::App* command, EnvOptions& options, bool required) {
  auto* env = command->add_option("--env", options.env, "environment name (see `covey envs`)")->type_name("NAME");
  if (required) env->required();
  add_param_option(command, options.params, "environment parameter as key=value (repeatable; see `covey envs`)");
}

EnvFactory make_factory(const EnvOptions& options) { return EnvFactory(options.env, parse_params(options.params)); }

void add_param_option(CLI::App* command, std::vector<std::string>& params, const std::string& description) {
  command->add_option("--param", params, description)->type_name("KEY=VALUE")->allow_extra_args(false);
}

std::map<std::string, std::string> parse_params(const std::vector<std::string>& params) {
  std::map<std::string, std::string> given;
  for (const std::string& assignment : params) parse_param_assignment(assignment, given);
  return given;
}

void require_at_least(const std::string& option, int64_t value, int64_t least) {
  if (value < least) {
    throw InputError(option + " must be at least " + std::to_string(least) + ", got " + std::to_string(value));
  }
}

void require_threads(const std::string& option, int64_t threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw InputError(option + " must be in [1, " + std::to_string(kMaxThreads) + "], got " + std::to_string(threads));
  }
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

std::vector<uint64_t> parse_episode_seeds(const std::string& text) {
  auto number = [&](const std::string& word) -> uint64_t {
    if (word.empty() || word.find_first_not_of("0123456789") != std::string::npos || word.size() > 19) {
      throw InputError("--episode-seeds '" + text + "': '" + word + "' is not a seed (a non-negative integer)");
    }
    return std::stoull(word);
  };
  std::vector<uint64_t> seeds;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t colon; (colon = text.find(':', start)) != std::string::npos; start = colon + 1) {
      parts.push_back(text.substr(start, colon - start));
    }
    parts.push_back(text.substr(start));
    if (parts.size() != 3) throw InputError("--episode-seeds '" + text + "' must be FIRST:END:STEP or a comma list");
    const uint64_t first = number(parts[0]), end = number(parts[1]), step = number(parts[2]);
    if (step == 0 || end <= first || (end - first) / step > 1'000'000) {
      throw InputError("--episode-seeds '" + text + "' must have END > FIRST, STEP > 0 and at most 1,000,000 seeds");
    }
    for (uint64_t s = first; s < end; s += step) seeds.push_back(s);
  } else {
    size_t start = 0;
    for (size_t comma; (comma = text.find(',', start)) != std::string::npos; start = comma + 1) {
      seeds.push_back(number(text.substr(start, comma - start)));
    }
    seeds.push_back(number(text.substr(start)));
  }
  return seeds;
}

void require_constant_action(const EnvSpec& spec, int64_t action) {
  for (const auto& group : spec.groups) {
    if (!group.action_space.is_discrete() || action >= group.action_space.n()) {
      throw InputError("--action " + std::to_string(action) + ": group " + group.name + "'s actions are " +
                       group.action_space.to_string() + " (a constant action needs Discrete groups with more than " +
                       std::to_string(action) + " actions)");
    }
  }
}

}  // namespace covey::cli
