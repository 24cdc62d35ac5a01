#include "covey/config/run_config.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "covey/config/algorithm_schema.h"
#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/env/scripted_policy.h"

namespace covey::config {

const std::vector<ParamDef>& env_section_params() {
  static const std::vector<ParamDef> defs = {
      ParamDef::integer("num_envs", 128, 1, 1 << 20, "env copies stepped together while training"),
      ParamDef::integer("threads", 1, 1, 1024, "env stepping threads (the calling thread counts)"),
  };
  return defs;
}

const std::vector<ParamDef>& train_params() {
  static const std::vector<ParamDef> defs = {
      ParamDef::integer("total_env_steps", 10'000'000, 1, int64_t{1} << 50, "training budget in env-steps"),
      ParamDef::integer("total_episodes", 0, 0, int64_t{1} << 50,
                        "training budget in finished training episodes, besides total_env_steps (0: none); the "
                        "iteration in which the budget's last episode ends is the last"),
      ParamDef::boolean("episode_log", false, "write episodes.csv: one row per training episode"),
      ParamDef::integer("log_every", 50'000, 1, int64_t{1} << 50, "env-steps between metrics.csv rows"),
      ParamDef::integer("eval_every", 100'000, 0, int64_t{1} << 50,
                        "env-steps between greedy evaluations (0: none during training)"),
      ParamDef::integer("eval_episodes", 200, 1, 1 << 24, "episodes per evaluation during training"),
      ParamDef::integer("final_eval_episodes", 1000, 0, 1 << 24, "episodes of the evaluation at the end (eval.json)"),
      ParamDef::integer("eval_seed", 0, 0, int64_t{1} << 52,
                        "evaluation episode j starts from seed (eval_seed, j): the same episodes for every run"),
      ParamDef::integer("eval_num_envs", 200, 1, 1 << 20, "envs stepped together while evaluating"),
      ParamDef::integer("eval_seeds_from", -1, -1, int64_t{1} << 52,
                        ">= 0: evaluation episode j resets with seed eval_seeds_from + j * eval_seeds_step "
                        "itself (a reference's seed list, CACC's 2000, 2010, ...); -1: derived seeds"),
      ParamDef::integer("eval_seeds_step", 1, 1, int64_t{1} << 40, "step of the listed evaluation seeds"),
      ParamDef::integer("validation_seeds_from", -1, -1, int64_t{1} << 52,
                        ">= 0: the evaluations during training reset episode j with seed validation_seeds_from + "
                        "j * validation_seeds_step, held-out seeds that must not meet the final evaluation's; "
                        "-1: they use the final evaluation's seeds"),
      ParamDef::integer("validation_seeds_step", 1, 1, int64_t{1} << 40, "step of the validation seeds"),
      ParamDef::choice("select_policy", "last", {"last", "best_validation"},
                       "the policy eval.json scores and `covey eval RUN` loads: the last one, or the one whose "
                       "evaluation during training, on the validation seeds, had the best select_metric "
                       "(checkpoints/best/; eval_last.json then scores the last one)"),
      ParamDef::text("select_metric", "return",
                     "what best_validation compares: \"return\", the mean return over the learning groups, or one "
                     "of the env's episode metrics (CACC: \"r_bar\", its reference's evaluation figure)"),
      ParamDef::choice("select_goal", "max", {"max", "min"}, "whether a larger or a smaller select_metric is better"),
      ParamDef::integer("checkpoint_every", 1'000'000, 1, int64_t{1} << 50, "env-steps between checkpoints"),
      ParamDef::integer("keep_checkpoints", 3, 1, 1 << 20, "checkpoints kept (oldest deleted first)"),
      ParamDef::real("stop_at_return", std::numeric_limits<double>::quiet_NaN(), -1e300, 1e300,
                     "stop once a greedy evaluation's mean return (over the learning groups) reaches this, "
                     "confirmed on the final evaluation's episodes when it had fewer; unset: train the whole budget"),
      ParamDef::integer("torch_threads", 0, 0, 1024, "threads for LibTorch's updates (0: one per core)"),
      ParamDef::choice("blas_kernels", "openblas", {"openblas", "avx512"},
                       "the kernels OpenBLAS computes products with: its own pick for the CPU, or its AVX-512 "
                       "ones where the CPU has AVX-512 (faster on AMD Zen 4, which Debian's OpenBLAS does not "
                       "recognise); they round differently, so a policy records it and covey eval uses it too"),
      ParamDef::integer("learner_threads", 1, 1, 2,
                        "threads an update runs its independent networks on: 2 takes each minibatch's actor "
                        "and critic steps side by side (the PPO and A2C families); the results are the same "
                        "for 1 and 2"),
  };
  return defs;
}

namespace {

// "learn", or the name of a scripted policy that acts for this group of this env.
std::vector<std::string> group_policy_names(const std::string& env, const std::string& group) {
  std::vector<std::string> names = {"learn"};
  for (const auto& n : scripted_policy_names(env, group)) names.push_back(n);
  return names;
}

// select_policy = "best_validation" needs evaluations during training on seeds of their own: a
// policy chosen on the final evaluation's seeds would be scored on the episodes that chose it.
void check_validation(const ParamValues& t, const EnvSpec& spec, const std::string& source) {
  if (const std::string metric = t.get_text("select_metric"); metric != "return") {
    std::string names = "return";
    bool found = false;
    for (const auto& m : spec.metrics) {
      names += ", " + m.name;
      found |= m.name == metric;
    }
    if (!found) {
      throw InputError(source + " [train] select_metric = \"" + metric + "\": env " + spec.name +
                       " reports no such episode metric (it has: " + names + ")");
    }
  }
  const int64_t from = t.get_int("validation_seeds_from"), step = t.get_int("validation_seeds_step");
  if (t.get_choice("select_policy") == "best_validation") {
    if (from < 0) {
      throw InputError(source + " [train] select_policy = \"best_validation\" needs validation_seeds_from >= 0 "
                                "(held-out seeds for the evaluations during training), not " + std::to_string(from));
    }
    if (t.get_int("eval_every") == 0) {
      throw InputError(source + " [train] select_policy = \"best_validation\" needs eval_every > 0 (the "
                                "evaluations it chooses among), not 0");
    }
  }
  const int64_t eval_from = t.get_int("eval_seeds_from"), eval_step = t.get_int("eval_seeds_step");
  if (from < 0 || eval_from < 0) return;
  const int64_t finals = t.get_int("final_eval_episodes");
  for (int64_t j = 0; j < t.get_int("eval_episodes"); ++j) {
    const int64_t seed = from + j * step;
    if (seed >= eval_from && (seed - eval_from) % eval_step == 0 && (seed - eval_from) / eval_step < finals) {
      throw InputError(source + " [train] validation_seeds_from = " + std::to_string(from) + ": validation seed " +
                       std::to_string(seed) + " is also a final-evaluation seed (eval_seeds_from = " +
                       std::to_string(eval_from) + ", eval_seeds_step = " + std::to_string(eval_step) +
                       "); choose seeds held out from it");
    }
  }
}

std::string scalar_text(const toml::node& node, const std::string& where) {
  if (auto v = node.as_string()) return v->get();
  if (auto v = node.as_boolean()) return v->get() ? "true" : "false";
  if (auto v = node.as_integer()) return std::to_string(v->get());
  if (auto v = node.as_floating_point()) {
    char buffer[64];
    auto r = std::to_chars(buffer, buffer + sizeof buffer, v->get());
    return std::string(buffer, r.ptr);
  }
  throw InputError(where + " must be a single value (a string, number or boolean)");
}

std::map<std::string, std::string> section_values(const toml::table* table, const std::string& where) {
  std::map<std::string, std::string> out;
  if (!table) return out;
  for (const auto& [key, node] : *table) {
    const std::string k(key.str());
    out[k] = scalar_text(node, where + " key '" + k + "'");
  }
  return out;
}

const toml::table* optional_table(const toml::table& root, const std::string& key, const std::string& source) {
  const toml::node* node = root.get(key);
  if (!node) return nullptr;
  if (!node->is_table()) throw InputError(source + ": '" + key + "' must be a table ([" + key + "])");
  return node->as_table();
}

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + assignment + "' must have the form section.key=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty()) throw InputError("--set '" + assignment + "': empty key in '" + path + "'");
  }
  toml::table* table = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = table->get(parts[i]);
    if (!next) {
      table->insert(parts[i], toml::table{});
      next = table->get(parts[i]);
    }
    if (!next->is_table()) throw InputError("--set '" + assignment + "': '" + parts[i] + "' is not a section");
    table = next->as_table();
  }
  // A TOML value when the text is one ("3", "1e-4", "true", "\"x\""), else the text as a string.
  try {
    toml::table parsed = toml::parse("v = " + text);
    if (const toml::node* v = parsed.get("v"); v && !v->is_table() && !v->is_array()) {
      v->visit([&](auto&& value) { table->insert_or_assign(parts.back(), value); });
      return;
    }
  } catch (const toml::parse_error&) {
  }
  table->insert_or_assign(parts.back(), text);
}

std::string string_key(const toml::table& root, const std::string& key, const std::string& def,
                       const std::string& source, bool required) {
  const toml::node* node = root.get(key);
  if (!node) {
    if (required) throw InputError(source + ": missing key '" + key + "'");
    return def;
  }
  if (!node->is_string()) throw InputError(source + ": '" + key + "' must be a string");
  return node->as_string()->get();
}

void check_top_level(const toml::table& root, const std::string& source) {
  const std::vector<std::string> keys = {"name", "seed", "algo", "device", "env", "algo_params", "model", "train", "groups"};
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
    std::string msg = source + ": unknown key '" + k + "'";
    const std::string near = nearest_name(k, keys);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    std::string list;
    for (const auto& v : keys) list += (list.empty() ? "" : ", ") + v;
    throw InputError(msg + "; valid top-level keys: " + list);
  }
}

// A TOML basic string.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string toml_value_text(const ParamDef& def, const ParamValues& values) {
  const std::string text = values.text(def.name);
  if (def.type == ParamDef::Type::kChoice || def.type == ParamDef::Type::kText) return quoted(text);
  if (def.type == ParamDef::Type::kDouble && text.find_first_of(".eEn") == std::string::npos) return text + ".0";
  return text;
}

void write_section(std::ostringstream& out, const std::string& header, const ParamValues& values) {
  out << "\n[" << header << "]\n";
  for (const auto& def : values.defs()) {
    const std::string text = values.text(def.name);
    if (text == "nan") {
      out << "# " << def.name << " unset: " << def.doc << "\n";
      continue;
    }
    out << def.name << " = " << toml_value_text(def, values) << "\n";
  }
}


// [algo_params] and [model] as given, by section name.
using Sections = std::map<std::string, std::map<std::string, std::string>>;

std::pair<std::string, std::string> split_key(const std::string& dotted) {
  const auto dot = dotted.find('.');
  return {dotted.substr(0, dot), dotted.substr(dot + 1)};
}

const std::vector<ParamDef>& section_defs(const AlgorithmSchema& algo, const std::string& section) {
  return section == "model" ? algo.model_params : algo.params;
}

// The families that learn on replay: their groups may mix in one run (covey/algos/off_policy.h).
bool off_policy(const AlgorithmSchema& algo) {
  return algo.family == "value-based" || algo.family == "actor-critic on replay";
}

bool declares(const std::vector<ParamDef>& defs, const std::string& key) {
  return std::any_of(defs.begin(), defs.end(), [&](const ParamDef& d) { return d.name == key; });
}

std::string names_of(const std::vector<ParamDef>& defs) {
  std::string list;
  for (const auto& d : defs) list += (list.empty() ? "" : ", ") + d.name;
  return list;
}

// Why `section.key` is not one of the algorithm's keys, and what to write instead: its new name,
// the section the algorithm reads it from, the algorithms that do read it, or the nearest key.
std::string unread_key_error(const std::string& source, const AlgorithmSchema& algo, const std::string& section,
                             const std::string& key) {
  const std::string dotted = section + "." + key;
  std::string hint;
  for (const auto& r : algo.renamed) {
    if (r.from == dotted) hint = "renamed: it is " + r.to + " now";
  }
  const std::string other = section == "model" ? "algo_params" : "model";
  if (hint.empty() && declares(section_defs(algo, other), key)) hint = "it reads " + other + "." + key;
  if (hint.empty()) {
    std::string readers;
    for (const auto& e : algorithm_schemas()) {
      if (declares(section_defs(e, section), key)) readers += (readers.empty() ? "" : ", ") + e.name;
    }
    if (!readers.empty()) hint = "read by " + readers;
  }
  if (hint.empty()) {
    std::vector<std::string> names;
    for (const auto& d : section_defs(algo, section)) names.push_back(d.name);
    const std::string near = nearest_name(key, names);
    if (!near.empty()) hint = "did you mean '" + near + "'?";
  }
  std::string msg = source + ": algorithm " + algo.name + " does not read " + dotted;
  if (!hint.empty()) msg += " (" + hint + ")";
  const auto& defs = section_defs(algo, section);
  return msg + "; its [" + section + "] keys: " + (defs.empty() ? std::string("none") : names_of(defs));
}

bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  return !a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0' && x == y;
}

// An earlier covey's names, made today's: a renamed key takes its new name, over what that name
// held (the earlier covey did not read it there); a removed option goes if it was off.
void translate_earlier_keys(const AlgorithmSchema& algo, Sections& sections, RunConfig& c,
                            const std::string& source) {
  for (const auto& r : algo.renamed) {
    const auto [from_section, from_key] = split_key(r.from);
    const auto [to_section, to_key] = split_key(r.to);
    auto& from = sections[from_section];
    const auto it = from.find(from_key);
    if (it == from.end()) continue;
    auto& to = sections[to_section];
    if (const auto old = to.find(to_key); old != to.end()) c.ignored.push_back(r.to + " = " + old->second);
    to[to_key] = it->second;
    from.erase(it);
    c.renamed.push_back(r.from + " -> " + r.to);
  }
  for (const auto& r : algo.removed) {
    const auto [section, key] = split_key(r.key);
    auto& values = sections[section];
    const auto it = values.find(key);
    if (it == values.end()) continue;
    if (!same_value(it->second, r.off)) {
      throw InputError(source + ": " + r.key + " = " + it->second + ": this covey no longer has that option; a run " +
                       "that had it off (" + r.off + ") resumes, this one cannot continue as it ran");
    }
    c.ignored.push_back(r.key + " = " + it->second);
    values.erase(it);
  }
}

// Keeps the keys of `section` the algorithm reads. Another key is an InputError (kWritten) or, in
// a run directory, dropped into c.ignored.
void keep_read_keys(const AlgorithmSchema& algo, const std::string& section,
                    std::map<std::string, std::string>& values, ConfigOrigin origin, RunConfig& c,
                    const std::string& source) {
  const auto& defs = section_defs(algo, section);
  for (auto it = values.begin(); it != values.end();) {
    if (declares(defs, it->first)) {
      ++it;
      continue;
    }
    if (origin == ConfigOrigin::kWritten) throw InputError(unread_key_error(source, algo, section, it->first));
    c.ignored.push_back(section + "." + it->first + " = " + it->second);
    it = values.erase(it);
  }
}

std::string earlier_keys_warning(const RunConfig& c, const std::string& source) {
  if (c.renamed.empty() && c.ignored.empty()) return "";
  std::string w = "warning: " + source + " names keys as an earlier covey did";
  auto list = [](const std::vector<std::string>& items) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
    return out;
  };
  if (!c.renamed.empty()) w += "; renamed: " + list(c.renamed);
  if (!c.ignored.empty()) w += "; ignored (algorithm " + c.algo + " does not read them): " + list(c.ignored);
  return w;
}

}  // namespace

RunConfig parse_run_config(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides, ConfigOrigin origin) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw InputError(msg.str());
  }
  for (const auto& o : overrides) apply_override(root, o);
  check_top_level(root, source);

  RunConfig c;
  c.name = string_key(root, "name", "run", source, false);
  if (c.name.empty() || c.name.find_first_of("/\\ ") != std::string::npos) {
    throw InputError(source + ": name '" + c.name + "' must be non-empty, without '/', '\\' or spaces");
  }
  if (const toml::node* seed = root.get("seed")) {
    if (!seed->is_integer() || seed->as_integer()->get() < 0) {
      throw InputError(source + ": seed must be a non-negative integer");
    }
    c.seed = static_cast<uint64_t>(seed->as_integer()->get());
  }
  c.algo = string_key(root, "algo", "", source, true);
  const auto& algo = find_algorithm_schema(c.algo);
  c.device = string_key(root, "device", "cpu", source, false);

  const toml::table* env = optional_table(root, "env", source);
  if (!env) throw InputError(source + ": missing section [env] (with at least name = \"...\")");
  c.env_name = string_key(*env, "name", "", source + " [env]", true);
  std::map<std::string, std::string> env_keys = section_values(nullptr, "");
  for (const auto& [key, node] : *env) {
    const std::string k(key.str());
    if (k == "name") continue;
    if (k == "params") {
      if (!node.is_table()) throw InputError(source + " [env]: 'params' must be a table ([env.params])");
      c.env_params = section_values(node.as_table(), source + " [env.params]");
      continue;
    }
    if (k == "eval_params") {
      if (!node.is_table()) throw InputError(source + " [env]: 'eval_params' must be a table ([env.eval_params])");
      c.eval_env_params = section_values(node.as_table(), source + " [env.eval_params]");
      continue;
    }
    env_keys[k] = scalar_text(node, source + " [env] key '" + k + "'");
  }
  std::vector<ParamDef> env_defs = env_section_params();
  c.env = resolve_params(source + " [env]", env_defs, env_keys);
  const EnvFactory factory(c.env_name, c.env_params);  // validates the env and its parameters
  if (!c.eval_env_params.empty()) {
    const EnvFactory evaluated(c.env_name, c.resolved_eval_env_params());
    if (!same_agent_interface(factory.spec(), evaluated.spec())) {
      throw InputError(source + " [env.eval_params]: these parameters change the agents, observations or actions; "
                                "only parameters that keep them (such as train_reward) may differ in evaluation");
    }
  }

  Sections sections;
  sections["algo_params"] =
      section_values(optional_table(root, "algo_params", source), source + " [algo_params]");
  sections["model"] = section_values(optional_table(root, "model", source), source + " [model]");
  if (origin == ConfigOrigin::kRunDirectory) translate_earlier_keys(algo, sections, c, source);
  for (auto& [section, values] : sections) keep_read_keys(algo, section, values, origin, c, source);
  c.warning = earlier_keys_warning(c, source);
  c.algo_params = resolve_params(source + " [algo_params] (" + c.algo + ")", algo.params, sections["algo_params"]);
  c.model = resolve_params(source + " [model] (" + c.algo + ")", algo.model_params, sections["model"]);
  c.train = resolve_params(source + " [train]", train_params(),
                           section_values(optional_table(root, "train", source), source + " [train]"));
  check_validation(c.train, factory.spec(), source);

  for (const auto& g : factory.spec().groups) c.group_policy[g.name] = "learn";
  std::map<std::string, std::pair<std::string, std::map<std::string, std::string>>> group_algo_sections;
  if (const toml::table* groups = optional_table(root, "groups", source)) {
    std::vector<std::string> names;
    for (const auto& g : factory.spec().groups) names.push_back(g.name);
    for (const auto& [key, node] : *groups) {
      const std::string g(key.str());
      const std::string where = source + " [groups." + g + "]";
      if (!c.group_policy.count(g)) {
        std::string msg = where + ": env " + c.env_name + " has no group '" + g + "'";
        const std::string near = nearest_name(g, names);
        if (!near.empty()) msg += " (did you mean '" + near + "'?)";
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw InputError(msg + "; its groups: " + list);
      }
      if (!node.is_table()) throw InputError(where + " must be a table");
      toml::table group = *node.as_table();
      std::map<std::string, std::string> own_params;
      bool has_params = false;
      if (const toml::node* params = group.get("algo_params")) {
        if (!params->is_table()) throw InputError(where + ": 'algo_params' must be a table ([groups." + g + ".algo_params])");
        own_params = section_values(params->as_table(), source + " [groups." + g + ".algo_params]");
        has_params = true;
        group.erase("algo_params");
      }
      // "checkpoint:<path>", a group trained in another run, names a path the config can check
      // exists; the trainer loads it (covey/policy/fixed_policy.h).
      std::string checkpoint;
      if (const toml::node* policy = group.get("policy"); policy && policy->is_string()) {
        const std::string text = policy->as_string()->get();
        if (text.rfind("checkpoint:", 0) == 0) {
          const std::string path = text.substr(std::string("checkpoint:").size());
          std::error_code ec;
          if (path.empty() || !std::filesystem::is_directory(path, ec)) {
            throw InputError(where + ": policy = \"" + text + "\": '" + path +
                             "' is not a directory (a run directory or one of its checkpoints)");
          }
          checkpoint = text;
          group.erase("policy");
        }
      }
      const std::vector<ParamDef> group_defs = {
          ParamDef::choice("policy", "learn", group_policy_names(c.env_name, g), "how the group acts"),
          ParamDef::text("algo", "", "the algorithm the group learns with (default: the run's algo)")};
      const ParamValues values = resolve_params(where, group_defs, section_values(&group, where));
      c.group_policy[g] = checkpoint.empty() ? values.get_choice("policy") : checkpoint;
      const std::string group_algo = values.get_text("algo");
      if (c.group_policy[g] != "learn" && (has_params || !group_algo.empty())) {
        throw InputError(where + ": policy = \"" + c.group_policy[g] + "\" does not learn, so it takes no algo or algo_params");
      }
      if (has_params || !group_algo.empty()) group_algo_sections[g] = {group_algo.empty() ? c.algo : group_algo, own_params};
    }
  }
  for (const auto& [g, entry] : group_algo_sections) {
    const auto& [name, own] = entry;
    const std::string where = source + " [groups." + g + "]";
    const AlgorithmSchema& group_algo = find_algorithm_schema(name);
    if (group_algo.family != algo.family && !(off_policy(group_algo) && off_policy(algo))) {
      const bool on_off = group_algo.family == "on-policy" || algo.family == "on-policy";
      throw InputError(where + ": algo " + name + " (" + group_algo.family + ") beside the run's algo " + c.algo + " (" +
                       algo.family + "): " +
                       (on_off ? "an on-policy learner trains on the rollout just collected and an off-policy one on "
                                 "its replay, so one run cannot serve both; train them in separate runs"
                               : "a run's groups learn with algorithms of one family"));
    }
    // A family that trains every group alike (value-based: one mixer over its groups) takes no
    // per-group algorithm or parameters from within itself; the other off-policy family may sit
    // beside it.
    if (group_algo.family == algo.family && !algo.per_group) {
      std::string per_group;
      for (const auto& e : algorithm_schemas()) {
        if (e.per_group) per_group += (per_group.empty() ? "" : ", ") + e.name;
      }
      throw InputError(where + ": the " + algo.family + " family trains every group with the run's algo and " +
                       "[algo_params]; per-group algorithms and hyperparameters are for " + per_group);
    }
    // The run's [algo_params] keys the group's algorithm reads, then the group's own.
    std::map<std::string, std::string> merged;
    for (const auto& [k, v] : sections["algo_params"]) {
      if (declares(group_algo.params, k)) merged[k] = v;
    }
    for (const auto& [k, v] : own) {
      if (!declares(group_algo.params, k)) {
        throw InputError(unread_key_error(source + " [groups." + g + ".algo_params]", group_algo, "algo_params", k));
      }
      merged[k] = v;
    }
    c.group_algo[g] = name;
    c.group_algo_params[g] =
        resolve_params(source + " [groups." + g + ".algo_params] (" + name + ")", group_algo.params, merged);
  }
  // The value-based groups beside a MADDPG-family run learn as one team (one learner, one mixer):
  // one algorithm, one [algo_params].
  std::string first_value_based;
  for (const auto& [g, name] : c.group_algo) {
    const AlgorithmSchema& group_algo = find_algorithm_schema(name);
    if (group_algo.family == algo.family || group_algo.family != "value-based") continue;
    if (first_value_based.empty()) {
      first_value_based = g;
      continue;
    }
    const std::string& first = c.group_algo.at(first_value_based);
    bool same = name == first;
    for (const auto& def : group_algo.params) {
      same = same && c.group_algo_params.at(g).text(def.name) == c.group_algo_params.at(first_value_based).text(def.name);
    }
    if (!same) {
      throw InputError(source + " [groups." + g + "]: algo " + name + " and its [algo_params] differ from group " +
                       first_value_based + "'s (" + first + "): a run's value-based groups learn as one team, with one "
                       "algorithm and one [algo_params] (one mixer spans them)");
    }
  }
  bool any_learns = false;
  for (const auto& [g, policy] : c.group_policy) any_learns |= policy == "learn";
  if (!any_learns) throw InputError(source + ": no group has policy = \"learn\"");
  return c;
}

namespace {

std::string read_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read config file " + path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_run_config(read_config_file(path), path, overrides);
}

RunConfig load_resolved_config(const std::string& path, const std::vector<std::string>& overrides,
                               std::ostream* warnings) {
  RunConfig c = parse_run_config(read_config_file(path), path, overrides, ConfigOrigin::kRunDirectory);
  if (warnings && !c.warning.empty()) *warnings << c.warning << "\n";
  return c;
}

std::map<std::string, std::string> RunConfig::resolved_eval_env_params() const {
  auto params = env_params;
  for (const auto& [k, v] : eval_env_params) params[k] = v;
  return params;
}

std::string RunConfig::to_toml() const {
  std::ostringstream out;
  out << "# The resolved configuration of this run: every key, defaults included.\n";
  out << "name = " << quoted(name) << "\n";
  out << "seed = " << seed << "\n";
  out << "algo = " << quoted(algo) << "\n";
  out << "device = " << quoted(device) << "\n";
  out << "\n[env]\nname = " << quoted(env_name) << "\n";
  for (const auto& def : env.defs()) out << def.name << " = " << env.text(def.name) << "\n";
  out << "\n[env.params]\n";
  const EnvFactory factory(env_name, env_params);
  for (const auto& def : factory.params().defs()) {
    out << def.name << " = " << toml_value_text(def, factory.params()) << "\n";
  }
  if (!eval_env_params.empty()) {
    out << "\n[env.eval_params]\n";
    for (const auto& def : factory.params().defs()) {
      if (eval_env_params.count(def.name)) {
        out << def.name << " = " << toml_value_text(def, EnvFactory(env_name, resolved_eval_env_params()).params()) << "\n";
      }
    }
  }
  write_section(out, "algo_params", algo_params);
  write_section(out, "model", model);
  write_section(out, "train", train);
  for (const auto& [g, policy] : group_policy) {
    out << "\n[groups." << g << "]\npolicy = " << quoted(policy) << "\n";
    if (const auto it = group_algo.find(g); it != group_algo.end()) {
      out << "algo = " << quoted(it->second) << "\n";
      write_section(out, "groups." + g + ".algo_params", group_algo_params.at(g));
    }
  }
  return out.str();
}

}  // namespace covey::config
