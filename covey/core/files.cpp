#include "covey/core/files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "covey/core/error.h"

namespace covey {

std::string temporary_path_for(const std::string& path) {
  static std::atomic<int> counter{0};
  const std::filesystem::path p(path);
  std::string name(1, '.');
  name.append(p.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(counter++));
  return (p.parent_path() / name).string();
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)), temp_(temporary_path_for(path_)) {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove(temp_.c_str());
  }
}

void AtomicFileWriter::append(const void* data, size_t bytes) noexcept {
  if (error_ != 0 || bytes == 0) return;
  if (std::fwrite(data, 1, bytes, file_) != bytes) error_ = errno != 0 ? errno : EIO;
}

void AtomicFileWriter::commit() {
  if (error_ == 0 && std::fflush(file_) != 0) error_ = errno != 0 ? errno : EIO;
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (error_ == 0 && closed != 0) error_ = errno != 0 ? errno : EIO;
  if (error_ != 0) {
    std::remove(temp_.c_str());
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(error_));
  }
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) {
    std::remove(temp_.c_str());
    throw std::runtime_error("cannot rename " + temp_ + " to " + path_ + ": " + ec.message());
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFileWriter out(path);
  out.append(content.data(), content.size());
  out.commit();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace covey
