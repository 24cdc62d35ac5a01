// SHA-256 against FIPS 180-2's test vectors, and a file's digest equal to its bytes' digest.
#include "covey/core/sha256.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

namespace covey {
namespace {

TEST(Sha256, MatchesThePublishedTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, AFilesDigestIsThatOfItsBytesAcrossReadBlocks) {
  const auto path = std::filesystem::temp_directory_path() / ("covey_sha256_test-" + std::to_string(getpid()) + ".bin");
  std::string bytes;
  for (int i = 0; i < 3 * (1 << 20) + 17; ++i) bytes += static_cast<char>((i * 131) % 251);
  { std::ofstream(path, std::ios::binary) << bytes; }
  const FileDigest d = digest_file(path.string());
  EXPECT_EQ(d.bytes, bytes.size());
  EXPECT_EQ(d.sha256, sha256_hex(bytes));
  std::filesystem::remove(path);
  EXPECT_THROW(digest_file(path.string()), std::runtime_error);
}

}  // namespace
}  // namespace covey
