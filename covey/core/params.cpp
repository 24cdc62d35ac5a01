#include "covey/core/params.h"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "covey/core/error.h"

namespace covey {

ParamDef ParamDef::boolean(std::string name, bool def, std::string doc) {
  return {std::move(name), Type::kBool, def ? 1.0 : 0.0, 0, 1, std::move(doc), {}, {}};
}
ParamDef ParamDef::integer(std::string name, int64_t def, int64_t min, int64_t max, std::string doc) {
  return {std::move(name), Type::kInt, static_cast<double>(def), static_cast<double>(min),
          static_cast<double>(max), std::move(doc), {}, {}};
}
ParamDef ParamDef::real(std::string name, double def, double min, double max, std::string doc) {
  return {std::move(name), Type::kDouble, def, min, max, std::move(doc), {}, {}};
}

ParamDef ParamDef::choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  const auto it = std::find(choices.begin(), choices.end(), def);
  if (it == choices.end()) throw std::logic_error("choice parameter '" + name + "': default is not a choice");
  const double index = static_cast<double>(it - choices.begin());
  ParamDef d{std::move(name), Type::kChoice, index, 0, static_cast<double>(choices.size() - 1), std::move(doc), {}, {}};
  d.choices = std::move(choices);
  return d;
}

ParamDef ParamDef::text(std::string name, std::string def, std::string doc) {
  return {std::move(name), Type::kText, 0, 0, 0, std::move(doc), {}, std::move(def)};
}

std::string ParamDef::default_string() const { return type == Type::kText ? default_text : format(default_value); }

std::string ParamDef::type_name() const {
  switch (type) {
    case Type::kBool: return "bool";
    case Type::kInt: return "int";
    case Type::kDouble: return "float";
    case Type::kChoice: {
      std::string out;
      for (const auto& c : choices) out += (out.empty() ? "" : "|") + c;
      return out;
    }
    case Type::kText: return "text";
  }
  return "?";
}

std::string ParamDef::format(double value) const {
  if (type == Type::kBool) return value != 0 ? "true" : "false";
  if (type == Type::kInt) return std::to_string(static_cast<int64_t>(value));
  if (type == Type::kChoice) return choices.at(static_cast<size_t>(value));
  if (type == Type::kText) throw std::logic_error("parameter '" + name + "' is text, not a number");
  // Shortest text that reads back as the same double ("0.1", not "0.10000000000000001").
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

double ParamValues::get(const std::string& name, ParamDef::Type type) const {
  auto def = std::find_if(defs_.begin(), defs_.end(), [&](const ParamDef& d) { return d.name == name; });
  if (def == defs_.end() || def->type != type) {
    // A programming error (the env asked for a parameter it did not declare), not user input.
    throw std::logic_error("parameter '" + name + "' is not declared with that type");
  }
  return type == ParamDef::Type::kText ? 0.0 : values_.at(name);
}

bool ParamValues::get_bool(const std::string& name) const { return get(name, ParamDef::Type::kBool) != 0; }
int64_t ParamValues::get_int(const std::string& name) const {
  return static_cast<int64_t>(get(name, ParamDef::Type::kInt));
}
double ParamValues::get_double(const std::string& name) const { return get(name, ParamDef::Type::kDouble); }
const std::string& ParamValues::get_choice(const std::string& name) const {
  const double index = get(name, ParamDef::Type::kChoice);
  for (const auto& d : defs_) {
    if (d.name == name) return d.choices.at(static_cast<size_t>(index));
  }
  throw std::logic_error("parameter '" + name + "' is not declared");
}

const std::string& ParamValues::get_text(const std::string& name) const {
  get(name, ParamDef::Type::kText);
  return texts_.at(name);
}

std::string ParamValues::text(const std::string& name) const {
  for (const auto& d : defs_) {
    if (d.name == name) return d.type == ParamDef::Type::kText ? texts_.at(name) : d.format(values_.at(name));
  }
  throw std::logic_error("parameter '" + name + "' is not declared");
}

std::string ParamValues::describe() const {
  std::string out;
  for (const auto& d : defs_) {
    if (!out.empty()) out += " ";
    out += d.name + "=" + text(d.name);
  }
  return out;
}

namespace {

std::string join_names(const std::vector<ParamDef>& defs) {
  std::string out;
  for (const auto& d : defs) out += (out.empty() ? "" : ", ") + d.name;
  return out.empty() ? "(none)" : out;
}

double parse_value(const std::string& owner, const ParamDef& def, const std::string& text) {
  const std::string where = owner + ": parameter " + def.name + "=" + text;
  if (def.type == ParamDef::Type::kBool) {
    if (text == "true" || text == "1") return 1;
    if (text == "false" || text == "0") return 0;
    throw InputError(where + " is not a bool (use true or false)");
  }
  if (def.type == ParamDef::Type::kChoice) {
    const auto it = std::find(def.choices.begin(), def.choices.end(), text);
    if (it != def.choices.end()) return static_cast<double>(it - def.choices.begin());
    std::string msg = where + " is not one of " + def.type_name();
    const std::string near = nearest_name(text, def.choices);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw InputError(msg);
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  double value = 0;
  if (def.type == ParamDef::Type::kInt) {
    long long v = std::strtoll(begin, &end, 10);
    if (!text.empty() && *end != '\0' && errno == 0) {
      // Integral values written as floats ("1e6", "2.0", as TOML configs write large counts).
      const double d = std::strtod(begin, &end);
      if (*end != '\0' || !std::isfinite(d) || d != std::floor(d) || std::fabs(d) > 9.0e15) {
        throw InputError(where + " is not an integer");
      }
      v = static_cast<long long>(d);
    }
    if (text.empty() || *end != '\0' || errno == ERANGE) throw InputError(where + " is not an integer");
    value = static_cast<double>(v);
  } else {
    value = std::strtod(begin, &end);
    if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(where + " is not a finite number");
    }
  }
  if (value < def.min || value > def.max) {
    throw InputError(where + " is out of range [" + def.format(def.min) + ", " + def.format(def.max) + "]");
  }
  return value;
}

}  // namespace

ParamValues resolve_params(const std::string& owner, const std::vector<ParamDef>& defs,
                           const std::map<std::string, std::string>& given) {
  ParamValues out;
  out.defs_ = defs;
  for (const auto& d : defs) {
    if (d.type == ParamDef::Type::kText) {
      out.texts_[d.name] = d.default_text;
    } else {
      out.values_[d.name] = d.default_value;
    }
  }
  std::vector<std::string> names;
  for (const auto& d : defs) names.push_back(d.name);
  for (const auto& [key, text] : given) {
    // A copy: clang 14 cannot capture a structured binding in a lambda.
    const std::string& name = key;
    auto def = std::find_if(defs.begin(), defs.end(), [&name](const ParamDef& d) { return d.name == name; });
    if (def == defs.end()) {
      std::string msg = owner + ": unknown parameter '" + key + "'";
      const std::string near = nearest_name(key, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      throw InputError(msg + "; valid parameters: " + join_names(defs));
    }
    if (def->type == ParamDef::Type::kText) {
      out.texts_[key] = text;
    } else {
      out.values_[key] = parse_value(owner, *def, text);
    }
  }
  return out;
}

void parse_param_assignment(const std::string& assignment, std::map<std::string, std::string>& into) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--param '" + assignment + "' must have the form key=value");
  }
  const std::string key = assignment.substr(0, eq);
  if (into.count(key)) throw InputError("--param " + key + " is given more than once");
  into[key] = assignment.substr(eq + 1);
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = static_cast<size_t>(-1);
  for (const auto& c : candidates) {
    const size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  if (best.empty() || best_distance * 2 > std::max(name.size(), best.size())) return "";
  return best;
}

}  // namespace covey
