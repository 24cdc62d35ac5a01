#include "covey/core/blas_check.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

namespace covey {

namespace {

constexpr const char* kBlas = "libblas.so.3";

// Directories the dynamic loader searches first: LD_LIBRARY_PATH, then the directory libc itself
// was loaded from (the multiarch directory where Debian's alternatives link lives).
std::vector<std::filesystem::path> search_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("LD_LIBRARY_PATH")) {
    std::stringstream list(env);
    std::string dir;
    while (std::getline(list, dir, ':')) {
      if (!dir.empty()) dirs.emplace_back(dir);
    }
  }
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&std::fprintf), &info) && info.dli_fname) {
    dirs.push_back(std::filesystem::path(info.dli_fname).parent_path());
  }
  return dirs;
}

// The real path of the libblas.so.3 the loader would find in search_dirs(), or "".
std::string find_blas() {
  for (const auto& dir : search_dirs()) {
    std::error_code error;
    const auto real = std::filesystem::canonical(dir / kBlas, error);
    if (!error) return real.string();
  }
  return "";
}

// Loads the library to ask it directly; also reports the path it resolved to.
bool loads_as_openblas(std::string& path, bool& present) {
  void* handle = dlopen(kBlas, RTLD_LAZY | RTLD_LOCAL);
  present = handle != nullptr;
  if (!handle) return false;
  const bool openblas = dlsym(handle, "openblas_get_config") != nullptr;
  link_map* map = nullptr;
  if (dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name && *map->l_name) {
    std::error_code error;
    const auto real = std::filesystem::canonical(map->l_name, error);
    path = error ? std::string(map->l_name) : real.string();
  }
  dlclose(handle);
  return openblas;
}

}  // namespace

bool is_openblas_path(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("openblas") != std::string::npos;
}

std::string blas_warning() {
  try {
    std::string path = find_blas();
    if (path.empty()) {
      // Not where Debian puts it: ask the loader (slower, but only on unusual layouts).
      bool present = false;
      if (loads_as_openblas(path, present) || !present) return "";
      if (path.empty()) path = kBlas;
    } else if (is_openblas_path(path)) {
      return "";
    }
    return "covey: warning: libblas.so.3 is " + path +
           ", not OpenBLAS; LibTorch runs about 5x slower with it (install libopenblas0-pthread, or select "
           "OpenBLAS with update-alternatives --config libblas.so.3-<arch>-linux-gnu)";
  } catch (...) {
    return "";  // a start-up hint must never stop the program
  }
}

void warn_if_blas_is_slow() {
  const std::string warning = blas_warning();
  if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
}

}  // namespace covey
