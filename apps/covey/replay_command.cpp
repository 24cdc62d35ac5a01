// `covey replay --env X [--param k=v ...] --state START.json --actions ACTIONS.json`: reproduce an
// episode from a recorded start, one JSON line per step.
//
// START.json is what the env's load_state() takes (for MPE: entities and hidden choices; for CACC:
// headways, velocities, accelerations and the leader's profile; an optional "t" says how many
// steps the episode has already run). ACTIONS.json is {"steps":[{"agent_0":3,...},...]}, or each
// step an array of actions in the env's agent order ([3, 0, 1, ...]): an integer per agent for
// Discrete spaces, an array of numbers for Box spaces. Everything is validated before anything is printed: the steps are checked and
// stepped once silently (legal-action masks depend on the state), then replayed from the start
// while printing. Each line is {"t":..,"obs":{..},"rewards":{..},"terminated":{..},"truncated":{..}}
// plus the env's step_facts() (CACC: "collision", "done"), with agents in env order and numbers
// printed with 17 significant digits (round-trip exact; observations are the env's float64 ones
// where it has them, as CACC's reference does, else float32 widened to double). Box actions outside their bounds are clipped as the
// reference does, or rejected with strict_actions=true.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/env/actions.h"
#include "covey/env/recorded_actions.h"

namespace covey::cli {

namespace {

struct ReplayOptions {
  EnvOptions env;
  std::string state_file;
  std::string actions_file;
};

void append_number(std::string& line, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  line += buffer;
}

void append_flags(std::string& line, const char* key, const EnvSpec& spec, const EnvOutputs& outputs, bool terminated) {
  line += ",\"";
  line += key;
  line += "\":{";
  bool first = true;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    for (int64_t i = 0; i < spec.groups[g].num_agents(); ++i) {
      const uint8_t flag = terminated ? outputs.groups[g].terminated[i] : outputs.groups[g].truncated[i];
      line += first ? "\"" : ",\"";
      line += spec.groups[g].agents[i] + "\":" + (flag ? "true" : "false");
      first = false;
    }
  }
  line += "}";
}

std::string step_line(int64_t t, const Env& env, const EnvOutputs& outputs) {
  const EnvSpec& spec = env.spec();
  std::string line = "{\"t\":" + std::to_string(t) + ",\"obs\":{";
  bool first = true;
  std::vector<double> exact;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const int64_t size = spec.groups[g].obs_size();
    exact.resize(spec.groups[g].num_agents() * size);
    const bool has_exact = env.observe_f64(g, exact.data());
    for (int64_t i = 0; i < spec.groups[g].num_agents(); ++i) {
      line += first ? "\"" : ",\"";
      line += spec.groups[g].agents[i] + "\":[";
      for (int64_t k = 0; k < size; ++k) {
        if (k) line += ",";
        append_number(line, has_exact ? exact[i * size + k] : static_cast<double>(outputs.groups[g].obs[i * size + k]));
      }
      line += "]";
      first = false;
    }
  }
  line += "},\"rewards\":{";
  first = true;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    for (int64_t i = 0; i < spec.groups[g].num_agents(); ++i) {
      line += first ? "\"" : ",\"";
      line += spec.groups[g].agents[i] + "\":";
      append_number(line, outputs.groups[g].reward[i]);
      first = false;
    }
  }
  line += "}";
  append_flags(line, "terminated", spec, outputs, true);
  append_flags(line, "truncated", spec, outputs, false);
  const nlohmann::json facts = env.step_facts();
  for (const auto& [key, value] : facts.items()) {
    line += ",\"" + key + "\":";
    if (value.is_number_float()) {
      append_number(line, value.get<double>());
    } else {
      line += value.dump();
    }
  }
  line += "}\n";
  return line;
}

std::unique_ptr<Env> load_start(const EnvFactory& factory, const nlohmann::json& state, const std::string& file) {
  std::unique_ptr<Env> env = factory.make();
  try {
    env->load_state(state);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  return env;
}

void run(const ReplayOptions& options) {
  const EnvFactory factory = make_factory(options.env);
  const EnvSpec& spec = factory.spec();
  const nlohmann::json state = read_json_file(options.state_file);
  std::unique_ptr<Env> env = load_start(factory, state, options.state_file);
  const nlohmann::json saved = env->save_state();
  const int64_t t0 = saved.contains("t") && saved["t"].is_number_integer() ? saved["t"].get<int64_t>() : 0;

  std::vector<EnvActions> actions;
  try {
    actions = parse_recorded_actions(read_json_file(options.actions_file), spec, spec.episode_limit - t0);
  } catch (const InputError& e) {
    const std::string what = e.what();
    // read_json_file already names the file.
    throw InputError(what.rfind(options.actions_file, 0) == 0 ? what : options.actions_file + ": " + what);
  }

  // Pass 1: check every step against the state it meets, without printing.
  EnvOutputs outputs(spec);
  env->observe(outputs.slot);
  for (size_t s = 0; s < actions.size(); ++s) {
    if (outputs.episode_end) {
      throw InputError(options.actions_file + ": steps[" + std::to_string(s) + "] comes after the episode ended at t=" +
                       std::to_string(t0 + static_cast<int64_t>(s)));
    }
    try {
      check_env_actions(spec, actions[s], outputs.slot, factory.strict_actions());  // clips in place
    } catch (const InputError& e) {
      throw InputError(options.actions_file + ": steps[" + std::to_string(s) + "]: " + e.what());
    }
    env->step(actions[s].slot, outputs.slot);
  }

  // Pass 2: replay from the start, printing. The actions are already clipped.
  env = load_start(factory, state, options.state_file);
  EnvOutputs replay(spec);
  env->observe(replay.slot);
  for (size_t s = 0; s < actions.size(); ++s) {
    env->step(actions[s].slot, replay.slot);
    const std::string line = step_line(t0 + static_cast<int64_t>(s) + 1, *env, replay);
    std::fwrite(line.data(), 1, line.size(), stdout);
  }
  std::fflush(stdout);
}

}  // namespace

void add_replay_command(CLI::App& app) {
  const auto [command, options] = add_command<ReplayOptions>(
      app, "replay",
      "reproduce an episode from a start state and recorded actions; prints one JSON line per step "
      "(t, obs, rewards, terminated, truncated) with 17 significant digits",
      run);
  add_env_options(command, options->env);
  command->add_option("--state", options->state_file, "START.json: the state the episode starts from")->required();
  command->add_option("--actions", options->actions_file, "ACTIONS.json: {\"steps\":[{agent: action, ...} or [action, ...], ...]}")
      ->required();
}

}  // namespace covey::cli
