// A checkpoint's files.json (covey/core/file_manifest.h), read as every checkpoint reader reads it
// before LibTorch or the JSON parser sees the checkpoint's files: the input is the manifest, over
// two fixed files. It must be an InputError or a manifest that describes both files exactly.
#include <cstddef>
#include <cstdint>
#include <string>

#include "covey/core/error.h"
#include "covey/core/file_manifest.h"
#include "covey/core/files.h"
#include "fuzz/fuzz_support.h"

namespace {

const std::vector<std::string> kFiles = {"learner.pt", "state.json"};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string& dir = covey::fuzz::scratch_dir("manifest");
  covey::write_file_atomically(dir + "/learner.pt", std::string("PK\x03\x04 covey archive bytes", 24));
  covey::write_file_atomically(dir + "/state.json", "{\"format\": 1, \"env_steps\": 1000}\n");
  covey::write_file_manifest(dir, kFiles, "files.json");
  if (covey::fuzz::writing_seeds()) covey::fuzz::write_seed("manifest", covey::read_file(dir + "/files.json"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& dir = covey::fuzz::scratch_dir("manifest");
  covey::write_file_atomically(dir + "/files.json", std::string(reinterpret_cast<const char*>(data), size));
  try {
    covey::verify_file_manifest(dir, kFiles, "files.json", "checkpoint file");
  } catch (const covey::InputError&) {
  }
  return 0;
}
