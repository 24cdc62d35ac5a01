// Profile: where a piece of work's time goes, by named part, when someone asks (covey bench train
// prints one of a training run).
//
// Code under measurement wraps a part in a ProfileScope; with a null Profile the scope reads no
// clock and costs a branch, so the measured code keeps its scopes always. Parts are kept in the
// order they were first entered; a part entered inside another is counted in both (the report
// says which parts nest). The clock is the wall clock of the calling thread's work as it sees it:
// on the CPU, LibTorch's operations have finished when they return; on an accelerator they may not
// have, so a profile there measures launches, not kernels. Scopes may close on several threads at
// once (add() takes a lock); parts that ran side by side on two threads then add up to more than
// the wall-clock time they took.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace covey {

class Profile {
 public:
  struct Part {
    std::string name;
    double seconds = 0;
    int64_t calls = 0;
  };
  void add(const char* part, double seconds);
  // Read when no scope is open.
  const std::vector<Part>& parts() const { return parts_; }

 private:
  std::mutex mutex_;
  std::vector<Part> parts_;
};

class ProfileScope {
 public:
  ProfileScope(Profile* profile, const char* part) : profile_(profile), part_(part) {
    if (profile_) start_ = std::chrono::steady_clock::now();
  }
  ~ProfileScope() {
    if (profile_) profile_->add(part_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ProfileScope(const ProfileScope&) = delete;
  ProfileScope& operator=(const ProfileScope&) = delete;

 private:
  Profile* profile_;
  const char* part_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace covey
