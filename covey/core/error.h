// Errors that cross covey's public boundary.
//
// InputError: something a user supplied (a flag, a parameter, a state file, an action array) is
// wrong. Its message names the offending field and value. Command-line programs map it to exit
// code 2; every other exception maps to exit code 1.
#pragma once

#include <stdexcept>
#include <string>

namespace covey {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace covey
