#include "fuzz/fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "covey/core/files.h"

namespace covey::fuzz {

void contract_broken(const std::string& what) {
  std::fprintf(stderr, "contract broken: %s\n", what.c_str());
  std::abort();
}

bool writing_seeds() { return std::getenv("COVEY_FUZZ_SEEDS") != nullptr; }

void write_seed(const std::string& name, const std::string& bytes) {
  const char* dir = std::getenv("COVEY_FUZZ_SEEDS");
  if (!dir) return;
  std::filesystem::create_directories(dir);
  write_file_atomically((std::filesystem::path(dir) / name).string(), bytes);
}

std::string source_dir() { return COVEY_SOURCE_DIR; }

}  // namespace covey::fuzz
