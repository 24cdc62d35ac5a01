#include "covey/policy/policy_file.h"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/utc_time.h"

namespace covey::policy {

namespace {

constexpr const char* kMagic = "covey-policy";

std::string crc32_hex(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes at most 4 GiB per call; a policy is far below that, but feed it in pieces anyway.
  const size_t chunk = 1u << 30;
  for (size_t at = 0; at < bytes.size(); at += chunk) {
    const size_t n = std::min(chunk, bytes.size() - at);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
  }
  char text[16];
  std::snprintf(text, sizeof text, "%08lx", static_cast<unsigned long>(crc));
  return text;
}

}  // namespace

bool looks_like_policy_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string word(std::char_traits<char>::length(kMagic), '\0');
  in.read(word.data(), static_cast<std::streamsize>(word.size()));
  return in && word == kMagic;
}

void write_policy_file(const std::string& file, const nlohmann::json& policy, const std::string& networks,
                       const std::string& source) {
  const std::string policy_text = policy.dump();
  const std::string payload = policy_text + networks;
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& g : policy.at("groups")) groups.push_back({{"name", g.at("name")}, {"policy", g.at("policy")}});
  const nlohmann::json manifest = {{"format_version", kPolicyFileVersion},
                                   {"covey_version", COVEY_VERSION},
                                   {"created", utc_now("%Y-%m-%dT%H:%M:%SZ")},
                                   {"source", source},
                                   {"env", policy.at("env")},
                                   {"env_steps", policy.at("env_steps")},
                                   {"groups", groups},
                                   {"policy_bytes", policy_text.size()},
                                   {"model_bytes", networks.size()},
                                   {"crc32", crc32_hex(payload)}};
  write_file_atomically(file, std::string(kMagic) + " " + std::to_string(kPolicyFileVersion) + "\n" +
                                  manifest.dump() + "\n" + payload);
}

PolicyFileContents read_policy_file(const std::string& file) {
  return parse_policy_file(read_file(file), "policy file " + file);
}

PolicyFileContents parse_policy_file(std::string_view text, const std::string& where) {
  const size_t line1 = text.find('\n');
  const std::string magic = std::string(kMagic) + " ";
  if (line1 == std::string::npos || text.compare(0, magic.size(), magic) != 0) {
    throw InputError(where + ": not a covey policy file (it must start with '" + magic + "<version>')");
  }
  const std::string version_text(text.substr(magic.size(), line1 - magic.size()));
  int version = 0;
  try {
    size_t used = 0;
    version = std::stoi(version_text, &used);
    if (used != version_text.size()) throw std::invalid_argument(version_text);
  } catch (const std::exception&) {
    throw InputError(where + ": its format version '" + version_text + "' is not a number");
  }
  if (version > kPolicyFileVersion) {
    throw InputError(where + ": format version " + std::to_string(version) + " was written by a newer covey; this one " +
                     "reads format version " + std::to_string(kPolicyFileVersion) + " and older: update covey");
  }
  if (version < 1) throw InputError(where + ": format version " + std::to_string(version) + " does not exist");
  const size_t line2 = text.find('\n', line1 + 1);
  if (line2 == std::string::npos) throw InputError(where + ": truncated (no manifest line)");
  PolicyFileContents out;
  try {
    out.manifest = nlohmann::json::parse(text.substr(line1 + 1, line2 - line1 - 1));
    const size_t policy_bytes = out.manifest.at("policy_bytes").get<size_t>();
    const size_t model_bytes = out.manifest.at("model_bytes").get<size_t>();
    const std::string_view payload = text.substr(line2 + 1);
    // (Compared without adding them: sizes from a corrupt manifest could wrap around.)
    if (policy_bytes > payload.size() || model_bytes != payload.size() - policy_bytes) {
      throw InputError(where + ": truncated or padded: its manifest gives " + std::to_string(policy_bytes) + " + " +
                       std::to_string(model_bytes) + " payload bytes, the file holds " + std::to_string(payload.size()));
    }
    const std::string crc = out.manifest.at("crc32").get<std::string>();
    const std::string actual = crc32_hex(payload);
    if (actual != crc) throw InputError(where + ": corrupt: the payload's CRC-32 is " + actual + ", its manifest says " + crc);
    out.policy = nlohmann::json::parse(payload.substr(0, policy_bytes));
    out.networks = std::string(payload.substr(policy_bytes));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": its manifest or policy is not valid: " + e.what());
  }
  return out;
}

}  // namespace covey::policy
