#include "covey/train/process_setup.h"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <torch/torch.h>

namespace covey::train {

void configure_process() {
  // LibTorch frees a tensor's memory as soon as the tensor dies, and an update makes thousands of
  // megabyte-sized temporaries. With glibc's default thresholds each one is a fresh mmap (or heap
  // growth) whose pages fault in and are zeroed again: a third of the training time went to page
  // faults. Fixed thresholds keep freed memory in the heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Its pool reads OPENBLAS_NUM_THREADS when the library loads, before main: only its API is in time.
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
}

void set_torch_threads(int64_t threads) {
  const int64_t n = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  torch::set_num_threads(static_cast<int>(n));
}

bool cpu_has_avx512() {
  // libgcc's checks include the OS's support of the AVX-512 register state (XCR0).
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}

std::string select_blas_kernels(const std::string& kernels) {
  if (kernels != "openblas" && kernels != "avx512") {
    throw std::invalid_argument("select_blas_kernels: unknown kernels '" + kernels + "'");
  }
  // A runtime-dispatching OpenBLAS (Debian's) picks its kernels in its load-time constructor, from
  // OPENBLAS_CORETYPE or the CPU; quitting and re-running that step is how it is switched later.
  using Call = void (*)();
  using Name = char* (*)();
  const auto quit = reinterpret_cast<Call>(dlsym(RTLD_DEFAULT, "gotoblas_dynamic_quit"));
  const auto init = reinterpret_cast<Call>(dlsym(RTLD_DEFAULT, "gotoblas_dynamic_init"));
  const auto name = reinterpret_cast<Name>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (!quit || !init || !name) return "";
  // OPENBLAS_CORETYPE as the process started, restored for "openblas".
  static const std::optional<std::string> start_coretype = [] {
    const char* v = std::getenv("OPENBLAS_CORETYPE");
    return v ? std::optional<std::string>(v) : std::nullopt;
  }();
  static bool switched = false;
  const bool want_avx512 = kernels == "avx512" && cpu_has_avx512();
  if (want_avx512 == switched) return name();
  quit();
  if (want_avx512) {
    setenv("OPENBLAS_CORETYPE", "SKYLAKEX", 1);
  } else if (start_coretype) {
    setenv("OPENBLAS_CORETYPE", start_coretype->c_str(), 1);
  } else {
    unsetenv("OPENBLAS_CORETYPE");
  }
  init();
  switched = want_avx512;
  return name();
}

}  // namespace covey::train
