#include "covey/core/json_fields.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "covey/core/error.h"

namespace covey {

namespace {
std::string kind(const nlohmann::json& v) { return v.type_name(); }
}  // namespace

const nlohmann::json& json_field(const nlohmann::json& object, const std::string& key, const std::string& path) {
  if (!object.is_object()) throw InputError(path + " must be an object, got " + kind(object));
  auto it = object.find(key);
  if (it == object.end()) throw InputError((path.empty() ? "" : path + ".") + key + " is missing");
  return *it;
}

const nlohmann::json* json_optional_field(const nlohmann::json& object, const std::string& key,
                                          const std::string& path) {
  if (!object.is_object()) throw InputError(path + " must be an object, got " + kind(object));
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double json_number(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path + " must be a number, got " + value.dump());
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw InputError(path + " must be finite, got " + value.dump());
  return v;
}

int64_t json_integer(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number_integer()) throw InputError(path + " must be an integer, got " + value.dump());
  if (value.is_number_unsigned() && value.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) {
    throw InputError(path + " = " + value.dump() + " is past the largest integer covey reads");
  }
  return value.get<int64_t>();
}

int64_t json_integer_in(const nlohmann::json& value, int64_t min, int64_t max, const std::string& path) {
  const int64_t v = json_integer(value, path);
  if (v < min || v > max) {
    throw InputError(path + " = " + std::to_string(v) + " is outside [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return v;
}

std::array<uint64_t, 4> json_random_state(const nlohmann::json& value, const std::string& path) {
  std::array<uint64_t, 4> words{};
  if (!value.is_array() || value.size() != words.size()) {
    throw InputError(path + " must be 4 unsigned 64-bit integers, got " + value.dump());
  }
  for (size_t i = 0; i < words.size(); ++i) {
    if (!value[i].is_number_unsigned()) {
      throw InputError(path + "[" + std::to_string(i) + "] must be an unsigned 64-bit integer, got " + value[i].dump());
    }
    words[i] = value[i].get<uint64_t>();
  }
  if (words == std::array<uint64_t, 4>{}) throw InputError(path + " must not be all zero");
  return words;
}

std::string json_string(const nlohmann::json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path + " must be a string, got " + value.dump());
  return value.get<std::string>();
}

bool json_bool(const nlohmann::json& value, const std::string& path) {
  if (!value.is_boolean()) throw InputError(path + " must be true or false, got " + value.dump());
  return value.get<bool>();
}

const nlohmann::json& json_array(const nlohmann::json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path + " must be an array, got " + kind(value));
  return value;
}

std::vector<double> json_numbers(const nlohmann::json& value, const std::string& path, long size) {
  json_array(value, path);
  if (size >= 0 && value.size() != static_cast<size_t>(size)) {
    throw InputError(path + " must have " + std::to_string(size) + " numbers, got " + std::to_string(value.size()));
  }
  std::vector<double> out;
  out.reserve(value.size());
  for (size_t i = 0; i < value.size(); ++i) out.push_back(json_number(value[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

nlohmann::json read_json_file(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw InputError("cannot read " + filename);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number no double can hold (1e400).
    throw InputError(filename + ": malformed JSON: " + e.what());
  }
}

}  // namespace covey
