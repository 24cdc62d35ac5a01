// Process-wide settings for a program that trains or evaluates with LibTorch. They belong to the
// program, not to a library call: a program makes them once at start-up (the covey program in
// main, the learning tests before their first test), and train() leaves them alone.
//
// configure_process() makes glibc keep freed memory for reuse instead of returning it to the
// kernel after every tensor, and sets OpenBLAS's own thread pool to 1 thread (found with dlsym:
// absent is fine), so that it and LibTorch's pool never oversubscribe the cores.
// set_torch_threads() sets LibTorch's intra-op threads (0: one per core); `covey train` applies
// the run's train.torch_threads with it before training.
//
// select_blas_kernels() picks the kernels OpenBLAS computes every product with (LibTorch's and
// covey's own sgemm calls alike), by a run's train.blas_kernels:
//   "openblas": the ones OpenBLAS picked for this CPU when it loaded (or OPENBLAS_CORETYPE's);
//   "avx512":   its AVX-512 kernels (SkylakeX) where the CPU and the OS support AVX-512 F, CD, BW,
//               DQ and VL, and OpenBLAS's own pick elsewhere. Debian's OpenBLAS 0.3.21 does not
//               recognise AMD's AVX-512 CPUs (Zen 4) and runs its AVX2 kernels on them.
// Kernels round differently, so a run's results depend on them as on the CPU: a run, its resume
// and its evaluations use the same setting (the policy records it: covey/policy/policy_manifest.h).
// It must be called when no product is running (before training or evaluating). It returns the
// name of the kernels now in use ("SkylakeX", "Haswell", ...), or "" where the BLAS is not a
// runtime-dispatching OpenBLAS, which then keeps its own.
#pragma once

#include <cstdint>
#include <string>

namespace covey::train {

void configure_process();
void set_torch_threads(int64_t threads);
std::string select_blas_kernels(const std::string& kernels);
// Whether the CPU and the OS support the AVX-512 subsets OpenBLAS's SkylakeX kernels use.
bool cpu_has_avx512();

}  // namespace covey::train
