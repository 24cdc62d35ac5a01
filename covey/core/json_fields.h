// Reading user-supplied JSON with errors that name the field.
//
// Each reader takes the JSON value and its path for messages ("entities[2].p_pos") and throws
// InputError when the field is missing, of the wrong type, of the wrong length, or not finite.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace covey {

const nlohmann::json& json_field(const nlohmann::json& object, const std::string& key, const std::string& path);
const nlohmann::json* json_optional_field(const nlohmann::json& object, const std::string& key,
                                          const std::string& path);
double json_number(const nlohmann::json& value, const std::string& path);
int64_t json_integer(const nlohmann::json& value, const std::string& path);
// An integer within [min, max]; the message gives the range.
int64_t json_integer_in(const nlohmann::json& value, int64_t min, int64_t max, const std::string& path);
std::string json_string(const nlohmann::json& value, const std::string& path);
bool json_bool(const nlohmann::json& value, const std::string& path);
// An array of exactly `size` finite numbers (any size when size < 0).
std::vector<double> json_numbers(const nlohmann::json& value, const std::string& path, long size = -1);
const nlohmann::json& json_array(const nlohmann::json& value, const std::string& path);
// A saved FastRandom state: 4 unsigned 64-bit integers, not all zero (xoshiro256's one state
// that never leaves itself, which no seeded generator reaches).
std::array<uint64_t, 4> json_random_state(const nlohmann::json& value, const std::string& path);

// Parses a whole file; InputError naming the file on a read or parse error.
nlohmann::json read_json_file(const std::string& filename);

}  // namespace covey
