// What the fuzz harnesses share (fuzz/<name>_fuzz.cpp, built by make fuzz with libFuzzer, ASan and
// UBSan; scripts/fuzz.sh runs them).
//
// Each harness feeds one parser of user input with libFuzzer's bytes and holds it to covey's
// contract for bad input: a clean InputError, or a valid object that round-trips. Anything else
// (another exception, a crash, a sanitizer report, a hang, an allocation past the limit) fails it,
// and libFuzzer saves the input that did it. A broken contract that is not a crash (a rejected
// input that changed the env, an accepted one that does not round-trip) calls contract_broken().
#pragma once

#include <string>

namespace covey::fuzz {

// Prints what broke and aborts, so that libFuzzer reports the input.
[[noreturn]] void contract_broken(const std::string& what);

// Seed inputs: when the environment variable COVEY_FUZZ_SEEDS names a directory, a harness's
// LLVMFuzzerInitialize writes its seeds there (scripts/fuzz.sh starts each corpus from them).
bool writing_seeds();
void write_seed(const std::string& name, const std::string& bytes);

// The project's source directory, as the build configured it (for seeds made of its files).
std::string source_dir();

}  // namespace covey::fuzz
