// What the fuzz harnesses share (fuzz/<name>_fuzz.cpp, built by make fuzz with libFuzzer, ASan and
// UBSan; scripts/fuzz.sh runs them).
//
// Each harness feeds one parser of user input with libFuzzer's bytes and holds it to covey's
// contract for bad input: a clean InputError, or a valid object that round-trips. Anything else
// (another exception, a crash, a sanitizer report, a hang, an allocation past the limit) fails it,
// and libFuzzer saves the input that did it. A broken contract that is not a crash (a rejected
// input that changed the env, an accepted one that does not round-trip) calls contract_broken().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/env/env.h"
#include "covey/env/registry.h"

namespace covey::fuzz {

// Prints what broke and aborts, so that libFuzzer reports the input.
[[noreturn]] void contract_broken(const std::string& what);

// Seed inputs: when the environment variable COVEY_FUZZ_SEEDS names a directory, a harness's
// LLVMFuzzerInitialize writes its seeds there (scripts/fuzz.sh starts each corpus from them).
bool writing_seeds();
void write_seed(const std::string& name, const std::string& bytes);

// A directory for the harness's files, made on the first call (under the system's temporary
// directory, named for `name` and the process) and removed when the process exits; later calls
// return the same one whatever their `name`.
const std::string& scratch_dir(const std::string& name);

// Every registered env with its defaults, made once, and the state it starts from (reset with
// seed 1): a harness loads `start` before each input, so that an input's outcome depends on that
// input alone. The env harnesses pick one by an input's first byte.
struct EnvTarget {
  std::string name;
  std::string file_name;  // the name with '/' as '_', for seed files
  std::unique_ptr<EnvFactory> factory;
  std::unique_ptr<Env> env;
  nlohmann::json start;
};
std::vector<EnvTarget>& env_targets();
EnvTarget& env_target(uint8_t first_byte);

// The project's source directory, as the build configured it (for seeds made of its files).
std::string source_dir();

}  // namespace covey::fuzz
