#include "covey/train/process_setup.h"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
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

}  // namespace covey::train
