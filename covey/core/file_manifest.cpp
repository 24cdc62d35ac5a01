#include "covey/core/file_manifest.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/json_fields.h"
#include "covey/core/sha256.h"

namespace fs = std::filesystem;

namespace covey {
namespace {

bool is_sha256_hex(const std::string& s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace

void write_file_manifest(const std::string& dir, const std::vector<std::string>& names, const std::string& manifest_name) {
  nlohmann::json files = nlohmann::json::object();
  for (const auto& name : names) {
    const FileDigest d = digest_file((fs::path(dir) / name).string());
    files[name] = {{"bytes", d.bytes}, {"sha256", d.sha256}};
  }
  const nlohmann::json manifest = {{"format", 1}, {"files", files}};
  write_file_atomically((fs::path(dir) / manifest_name).string(), manifest.dump(2) + "\n");
}

void verify_file_manifest(const std::string& dir, const std::vector<std::string>& names, const std::string& manifest_name,
                          const std::string& label) {
  const std::string where = (fs::path(dir) / manifest_name).string();
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(read_file(where));
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400 (found by fuzz_file_manifest)
    throw InputError(label + " " + where + " is corrupt or truncated: " + e.what());
  }
  if (!manifest.is_object()) throw InputError(where + ": must be a JSON object");
  const int64_t format = json_integer(json_field(manifest, "format", where), where + ".format");
  if (format != 1) throw InputError(where + ".format: " + std::to_string(format) + " is not one this covey reads (1)");
  const nlohmann::json& files = json_field(manifest, "files", where);
  if (!files.is_object()) throw InputError(where + ".files must be an object");
  for (const auto& name : names) {
    const std::string entry_path = where + ".files." + name;
    const nlohmann::json& entry = json_field(files, name, where + ".files");
    if (!entry.is_object()) throw InputError(entry_path + " must be an object");
    const int64_t bytes = json_integer(json_field(entry, "bytes", entry_path), entry_path + ".bytes");
    const std::string sha256 = json_string(json_field(entry, "sha256", entry_path), entry_path + ".sha256");
    if (bytes < 0) throw InputError(entry_path + ".bytes: " + std::to_string(bytes) + " is negative");
    if (!is_sha256_hex(sha256)) throw InputError(entry_path + ".sha256: \"" + sha256 + "\" is not 64 lowercase hex digits");
    const fs::path file = fs::path(dir) / name;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError(label + " " + file.string() + " is missing");
    const auto size = fs::file_size(file, ec);
    if (ec) throw InputError(label + " " + file.string() + " cannot be read: " + ec.message());
    if (size != static_cast<uintmax_t>(bytes)) {
      throw InputError(label + " " + file.string() + " is " +
                       (size < static_cast<uintmax_t>(bytes) ? "truncated" : "longer than written") + ": " +
                       std::to_string(size) + " bytes, " + manifest_name + " records " + std::to_string(bytes));
    }
    FileDigest digest;
    try {
      digest = digest_file(file.string());
    } catch (const std::runtime_error& e) {
      throw InputError(label + " " + file.string() + ": " + e.what());
    }
    if (digest.sha256 != sha256) {
      throw InputError(label + " " + file.string() + " is corrupt: its SHA-256 is not the one " + manifest_name + " records");
    }
  }
}

}  // namespace covey
