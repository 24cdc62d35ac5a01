// The start-up BLAS check: which resolved library paths count as OpenBLAS, and what blas_warning()
// answers for a libblas.so.3 it finds first on LD_LIBRARY_PATH (the loader's first search place),
// whatever this machine has installed: fake library trees whose links lead to a reference BLAS or
// to OpenBLAS, so both answers are checked on every machine.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <unistd.h>

#include "covey/core/blas_check.h"

namespace covey {
namespace {

namespace fs = std::filesystem;

TEST(BlasCheck, RecognisesOpenBlasPaths) {
  EXPECT_TRUE(is_openblas_path("/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3"));
  EXPECT_TRUE(is_openblas_path("/opt/OpenBLAS/lib/libopenblas.so.0"));
  EXPECT_FALSE(is_openblas_path("/usr/lib/x86_64-linux-gnu/blas/libblas.so.3.11.0"));
  EXPECT_FALSE(is_openblas_path(""));
}

// Fake library directories, each holding a libblas.so.3 link as Debian's alternatives make it,
// and LD_LIBRARY_PATH set for the test's duration. blas_warning() only follows the links, so
// the targets need not be libraries. (The loader read LD_LIBRARY_PATH when the program started:
// changing it here affects nothing else.)
class BlasCheckOnFakeTrees : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("covey-blas-check-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    if (const char* old = std::getenv("LD_LIBRARY_PATH")) saved_ = old;
    reference_ = library_dir("reference", "blas/libblas.so.3.11.0");
    openblas_ = library_dir("openblas", "openblas-pthread/libblas.so.3");
    dangling_ = root_ / "dangling";
    fs::create_directories(dangling_);
    fs::create_symlink("nowhere/libblas.so.3", dangling_ / "libblas.so.3");
    empty_ = root_ / "empty";
    fs::create_directories(empty_);
  }
  void TearDown() override {
    if (saved_) {
      ::setenv("LD_LIBRARY_PATH", saved_->c_str(), 1);
    } else {
      ::unsetenv("LD_LIBRARY_PATH");
    }
    fs::remove_all(root_);
  }

  // root/name/libblas.so.3 -> target (relative), target an empty file.
  fs::path library_dir(const std::string& name, const std::string& target) {
    const fs::path dir = root_ / name;
    fs::create_directories((dir / target).parent_path());
    std::ofstream(dir / target) << "";
    fs::create_symlink(target, dir / "libblas.so.3");
    return dir;
  }
  static std::string search(const std::vector<fs::path>& dirs) {
    std::string list;
    for (const auto& d : dirs) {
      if (!list.empty()) list += ':';
      list += d.string();
    }
    ::setenv("LD_LIBRARY_PATH", list.c_str(), 1);
    return blas_warning();
  }

  fs::path root_, reference_, openblas_, dangling_, empty_;
  std::optional<std::string> saved_;
};

TEST_F(BlasCheckOnFakeTrees, AReferenceBlasGetsAOneLineWarningNamingItsRealPath) {
  const std::string warning = search({reference_});
  const std::string real = fs::canonical(reference_ / "libblas.so.3").string();
  EXPECT_NE(warning.find("libblas.so.3 is " + real + ", not OpenBLAS"), std::string::npos) << warning;
  EXPECT_EQ(warning.find('\n'), std::string::npos) << warning;
}

TEST_F(BlasCheckOnFakeTrees, OpenBlasBehindTheLinkGetsNoWarning) {
  EXPECT_EQ(search({openblas_}), "");
}

TEST_F(BlasCheckOnFakeTrees, TheFirstDirectoryHoldingTheLibraryDecides) {
  EXPECT_EQ(search({openblas_, reference_}), "");
  EXPECT_NE(search({reference_, openblas_}), "");
  // A directory without the file, or with a broken link, is passed over as the loader does.
  EXPECT_NE(search({empty_, dangling_, reference_}).find("blas/libblas.so.3.11.0"), std::string::npos);
  EXPECT_EQ(search({empty_, dangling_, openblas_, reference_}), "");
}

}  // namespace
}  // namespace covey
