// A checkpoint's files.json (covey/core/file_manifest.h), read as every checkpoint reader reads it
// before LibTorch or the JSON parser sees the checkpoint's files: the input is the manifest, over
// two fixed files. It must be an InputError or a manifest that describes both files exactly.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "covey/core/error.h"
#include "covey/core/file_manifest.h"
#include "covey/core/files.h"
#include "fuzz/fuzz_support.h"

namespace {

std::string& directory() {
  static std::string dir;
  return dir;
}

const std::vector<std::string> kFiles = {"learner.pt", "state.json"};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  directory() = (std::filesystem::temp_directory_path() / ("covey-fuzz-manifest-" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(directory());
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(directory(), ec);
  });
  covey::write_file_atomically(directory() + "/learner.pt", std::string("PK\x03\x04 covey archive bytes", 24));
  covey::write_file_atomically(directory() + "/state.json", "{\"format\": 1, \"env_steps\": 1000}\n");
  covey::write_file_manifest(directory(), kFiles, "files.json");
  if (covey::fuzz::writing_seeds()) covey::fuzz::write_seed("manifest", covey::read_file(directory() + "/files.json"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  covey::write_file_atomically(directory() + "/files.json", std::string(reinterpret_cast<const char*>(data), size));
  try {
    covey::verify_file_manifest(directory(), kFiles, "files.json", "checkpoint file");
  } catch (const covey::InputError&) {
  }
  return 0;
}
