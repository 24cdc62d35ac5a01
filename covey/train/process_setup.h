// Process-wide settings for a program that trains or evaluates with LibTorch. They belong to the
// program, not to a library call: a program makes them once at start-up (the covey program in
// main, the learning tests before their first test), and train() leaves them alone.
//
// configure_process() makes glibc keep freed memory for reuse instead of returning it to the
// kernel after every tensor, and sets OpenBLAS's own thread pool to 1 thread (found with dlsym:
// absent is fine), so that it and LibTorch's pool never oversubscribe the cores.
// set_torch_threads() sets LibTorch's intra-op threads (0: one per core); `covey train` applies
// the run's train.torch_threads with it before training.
#pragma once

#include <cstdint>

namespace covey::train {

void configure_process();
void set_torch_threads(int64_t threads);

}  // namespace covey::train
