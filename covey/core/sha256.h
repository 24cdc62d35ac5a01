// SHA-256 digests (OpenSSL's libcrypto), as lowercase hex: how a checkpoint's files.json records
// each file it holds, so that a reader finds a truncated or altered file before parsing a byte.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace covey {

std::string sha256_hex(std::string_view bytes);

struct FileDigest {
  uint64_t bytes = 0;
  std::string sha256;  // lowercase hex, 64 characters
};
// Reads the file in blocks; std::runtime_error naming the path when it cannot be read.
FileDigest digest_file(const std::string& path);

}  // namespace covey
