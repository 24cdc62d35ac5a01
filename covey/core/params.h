// Typed, validated parameters (an env's `--param key=value`, later config sections).
//
// A ParamDef declares one parameter: name, type, default, allowed range and a one-line doc.
// resolve_params() turns user-given strings into a ParamValues holding every declared parameter,
// typed and range-checked. It throws InputError for an unknown name (listing the valid ones and
// the nearest match), a value that does not parse as the declared type, or one out of range.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace covey {

struct ParamDef {
  enum class Type { kBool, kInt, kDouble, kChoice, kText };
  std::string name;
  Type type = Type::kInt;
  double default_value = 0;  // bools: 0 or 1
  double min = 0;            // inclusive range; ignored for bools
  double max = 0;
  std::string doc;
  std::vector<std::string> choices;  // kChoice: the allowed words; the value is an index into them
  std::string default_text;          // kText: the default (its content is checked by its user)

  static ParamDef boolean(std::string name, bool def, std::string doc);
  static ParamDef integer(std::string name, int64_t def, int64_t min, int64_t max, std::string doc);
  static ParamDef real(std::string name, double def, double min, double max, std::string doc);
  // One word out of a fixed list ("relu" or "tanh"); `def` must be one of `choices`.
  static ParamDef choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
  // Free text ("1; 0,2; 1"), taken as given; whoever reads it validates it, naming the parameter.
  static ParamDef text(std::string name, std::string def, std::string doc);

  std::string type_name() const;
  std::string format(double value) const;  // "true", "3", "0.5", "relu" (not for kText)
  std::string default_string() const;      // the default, formatted (kText: as declared)
};

class ParamValues {
 public:
  bool get_bool(const std::string& name) const;
  int64_t get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  const std::string& get_choice(const std::string& name) const;
  const std::string& get_text(const std::string& name) const;
  const std::vector<ParamDef>& defs() const { return defs_; }
  // The value formatted as it would be given ("3", "true", "relu").
  std::string text(const std::string& name) const;
  // Every declared parameter with its resolved value, formatted ("N=3").
  std::string describe() const;

 private:
  friend ParamValues resolve_params(const std::string&, const std::vector<ParamDef>&,
                                    const std::map<std::string, std::string>&);
  double get(const std::string& name, ParamDef::Type type) const;
  std::vector<ParamDef> defs_;
  std::map<std::string, double> values_;      // every parameter but kText ones
  std::map<std::string, std::string> texts_;  // kText parameters
};

// `owner` names what the parameters belong to in error messages ("env mpe/simple_spread").
ParamValues resolve_params(const std::string& owner, const std::vector<ParamDef>& defs,
                           const std::map<std::string, std::string>& given);

// Parses "key=value" (as given to --param) into the map; InputError if there is no '=' or the key
// is empty or repeated.
void parse_param_assignment(const std::string& assignment, std::map<std::string, std::string>& into);

// Levenshtein distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest to `name`, or "" when none is close (distance > half its length).
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace covey
