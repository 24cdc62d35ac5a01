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

namespace covey::cli {

namespace {

struct ReplayOptions {
  EnvOptions env;
  std::string state_file;
  std::string actions_file;
};

// Every step's actions, in the buffers an env takes them from.
using ParsedActions = std::vector<EnvActions>;

std::string agent_list(const EnvSpec& spec) {
  std::string out;
  for (const auto& a : spec.agent_names()) out += (out.empty() ? "" : ", ") + a;
  return out;
}

// Reads one agent's action at `path` into `into` (Discrete: one int32; Box: action_size floats).
// Range and finiteness are left to check_*_actions; here only types, lengths and float32 overflow.
void parse_agent_action(const AgentGroup& group, const nlohmann::json& value, const std::string& path,
                        int32_t* discrete, float* box) {
  if (group.action_space.is_discrete()) {
    if (!value.is_number_integer()) {
      throw InputError(path + " must be an integer action in " + group.action_space.to_string() + ", got " +
                       value.dump());
    }
    // Out of int32 range is out of the space: report it here, before narrowing would wrap it.
    const bool negative = value.is_number_unsigned() ? false : value.get<int64_t>() < 0;
    if (negative || (value.is_number_unsigned() ? value.get<uint64_t>() >= static_cast<uint64_t>(group.action_space.n())
                                                : value.get<int64_t>() >= group.action_space.n())) {
      throw InputError(path + " is " + value.dump() + ", outside " + group.action_space.to_string());
    }
    *discrete = static_cast<int32_t>(value.get<int64_t>());
    return;
  }
  const int64_t size = group.action_size();
  if (!value.is_array() || static_cast<int64_t>(value.size()) != size) {
    throw InputError(path + " must be an array of " + std::to_string(size) + " numbers for " +
                     group.action_space.to_string() + ", got " + value.dump());
  }
  for (int64_t k = 0; k < size; ++k) {
    const nlohmann::json& x = value[k];
    const std::string at = path + "[" + std::to_string(k) + "]";
    if (!x.is_number()) throw InputError(at + " must be a number, got " + x.dump());
    const double v = x.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > FLT_MAX) {
      throw InputError(at + " is " + x.dump() + ", not a finite float32");
    }
    box[k] = static_cast<float>(v);
  }
}

ParsedActions parse_actions(const nlohmann::json& file, const EnvSpec& spec, int64_t steps_left) {
  if (!file.is_object()) throw InputError("must be a JSON object with \"steps\", got " + file.dump().substr(0, 60));
  const nlohmann::json& steps = json_array(json_field(file, "steps", ""), "steps");
  if (static_cast<int64_t>(steps.size()) > steps_left) {
    throw InputError("steps has " + std::to_string(steps.size()) + " entries but the episode allows only " +
                     std::to_string(steps_left) + " more (episode limit " + std::to_string(spec.episode_limit) +
                     " minus the state's t); steps[" + std::to_string(steps_left) + "] is one too many");
  }
  ParsedActions out;
  const size_t groups = spec.groups.size();
  for (size_t s = 0; s < steps.size(); ++s) {
    const std::string path = "steps[" + std::to_string(s) + "]";
    const nlohmann::json& step = steps[s];
    if (step.is_array()) {
      if (static_cast<int64_t>(step.size()) != spec.num_agents()) {
        throw InputError(path + " has " + std::to_string(step.size()) + " actions; it needs one per agent (" +
                         std::to_string(spec.num_agents()) + ": " + agent_list(spec) + ")");
      }
    } else if (step.is_object()) {
      for (const auto& [agent, value] : step.items()) {
        if (spec.group_of(agent) < 0) {
          throw InputError(path + " names unknown agent '" + agent + "'; agents: " + agent_list(spec));
        }
      }
    } else {
      throw InputError(path + " must be an object of agent actions or an array of them in agent order, got " +
                       step.dump());
    }
    EnvActions& actions = out.emplace_back(spec);
    size_t position = 0;  // the agent's index in global agent order
    for (size_t g = 0; g < groups; ++g) {
      const AgentGroup& group = spec.groups[g];
      auto& discrete = actions.discrete[g];
      auto& box = actions.box[g];
      for (int64_t i = 0; i < group.num_agents(); ++i, ++position) {
        const std::string& agent = group.agents[i];
        const nlohmann::json* value = nullptr;
        std::string at;
        if (step.is_array()) {
          value = &step[position];
          at = path + "[" + std::to_string(position) + "] (" + agent + ")";
        } else {
          auto it = step.find(agent);
          if (it == step.end()) throw InputError(path + " has no action for agent " + agent);
          value = &*it;
          at = path + "." + agent;
        }
        parse_agent_action(group, *value, at, discrete.empty() ? nullptr : &discrete[i],
                           box.empty() ? nullptr : &box[i * group.action_size()]);
      }
    }
  }
  return out;
}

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

  ParsedActions actions;
  try {
    actions = parse_actions(read_json_file(options.actions_file), spec, spec.episode_limit - t0);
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
