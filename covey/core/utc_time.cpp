#include "covey/core/utc_time.h"

#include <ctime>

namespace covey {

std::string utc_now(const char* strftime_format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[64];
  const size_t n = std::strftime(text, sizeof text, strftime_format, &tm);
  return std::string(text, n);
}

}  // namespace covey
