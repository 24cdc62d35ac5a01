// Writing files so that a reader never sees half of one.
//
// write_file_atomically() writes to a temporary file in the same directory, flushes it, and
// renames it over the target (rename is atomic on POSIX file systems): the target holds either
// its old content or the whole new content, even if the program dies midway. Errors throw
// std::runtime_error naming the path.
#pragma once

#include <cstdio>
#include <string>

namespace covey {

void write_file_atomically(const std::string& path, const std::string& content);

// The same for a file written in pieces, by a producer that cannot take an error midway (such as
// LibTorch's archive writer, which aborts the program when its sink fails): append() never
// throws, keeps the first error and drops the bytes after it; commit() reports that error
// ("cannot write PATH: No space left on device") or flushes and renames the file into place.
// Destroyed uncommitted, it removes its temporary file.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);  // std::runtime_error when the file cannot be created
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void append(const void* data, size_t bytes) noexcept;
  void commit();

 private:
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  int error_ = 0;  // the first errno
};
// A temporary name next to `path` ("dir/.name.tmp-<pid>-<n>"), for writers that produce the file
// themselves before renaming it into place.
std::string temporary_path_for(const std::string& path);
std::string read_file(const std::string& path);  // InputError naming the path when unreadable

}  // namespace covey
