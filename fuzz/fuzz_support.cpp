#include "fuzz/fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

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

const std::string& scratch_dir(const std::string& name) {
  // Never destroyed: the exit handler that removes the directory runs after static destructors.
  static const std::string* dir = [&] {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("covey-fuzz-" + name + "-" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
    auto* made = new std::string(path.string());
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(*dir, ec);
    });
    return made;
  }();
  return *dir;
}

std::vector<EnvTarget>& env_targets() {
  static std::vector<EnvTarget> all = [] {
    std::vector<EnvTarget> out;
    for (const EnvEntry& entry : env_registry()) {
      EnvTarget t;
      t.name = t.file_name = entry.name;
      for (char& c : t.file_name) c = (c == '/') ? '_' : c;
      t.factory = std::make_unique<EnvFactory>(entry.name, std::map<std::string, std::string>{});
      t.env = t.factory->make();
      EnvOutputs out_buffers(t.factory->spec());
      t.env->reset(1, out_buffers.slot);
      t.start = t.env->save_state();
      out.push_back(std::move(t));
    }
    return out;
  }();
  return all;
}

EnvTarget& env_target(uint8_t first_byte) { return env_targets()[first_byte % env_targets().size()]; }

std::string source_dir() { return COVEY_SOURCE_DIR; }

}  // namespace covey::fuzz
