// The current UTC time as text, in a strftime format ("%Y%m%dT%H%M%SZ" names a run directory,
// "%Y-%m-%dT%H:%M:%SZ" dates a policy file).
#pragma once

#include <string>

namespace covey {

std::string utc_now(const char* strftime_format);

}  // namespace covey
