// Start-up check that the system BLAS is OpenBLAS.
//
// LibTorch on Debian calls BLAS through libblas.so.3, which the alternatives system points at
// either OpenBLAS or the reference BLAS; the reference one makes LibTorch about 5x slower.
// blas_warning() returns a one-line warning when libblas.so.3 resolves to something other than
// OpenBLAS, and "" when it is OpenBLAS or absent (then nothing is slowed down). It never throws.
//
// It must be cheap (well under 5 ms), and loading OpenBLAS is not (its constructor starts a thread
// pool: ~20 ms), so it follows the file the loader would pick (LD_LIBRARY_PATH, then libc's own
// directory, where Debian's alternatives link lives) to its real path and judges by that. Only
// when the file is elsewhere is it dlopened (lazily, no symbol bound) to look for OpenBLAS's own
// symbol openblas_get_config.
#pragma once

#include <string>

namespace covey {

std::string blas_warning();
// Prints blas_warning() on stderr when it is not empty.
void warn_if_blas_is_slow();
// Whether a resolved library path names OpenBLAS ("/usr/lib/.../openblas-pthread/libblas.so.3").
bool is_openblas_path(const std::string& path);

}  // namespace covey
