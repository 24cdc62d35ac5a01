#include "covey/core/profile.h"

namespace covey {

void Profile::add(const char* part, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& p : parts_) {
    if (p.name == part) {
      p.seconds += seconds;
      ++p.calls;
      return;
    }
  }
  parts_.push_back({part, seconds, 1});
}

}  // namespace covey
