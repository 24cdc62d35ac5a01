// Writing files so that a reader never sees half of one.
//
// write_file_atomically() writes to a temporary file in the same directory, flushes it, and
// renames it over the target (rename is atomic on POSIX file systems): the target holds either
// its old content or the whole new content, even if the program dies midway. Errors throw
// std::runtime_error naming the path.
#pragma once

#include <string>

namespace covey {

void write_file_atomically(const std::string& path, const std::string& content);
// A temporary name next to `path` ("dir/.name.tmp-<pid>-<n>"), for writers that produce the file
// themselves before renaming it into place.
std::string temporary_path_for(const std::string& path);
std::string read_file(const std::string& path);  // InputError naming the path when unreadable

}  // namespace covey
