#pragma once
#include <stdexcept>
#include <string>

namespace tres::core {

// Bad input from a user (command line, file): the message says what is wrong and what is allowed.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace tres::core
