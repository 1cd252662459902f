#pragma once
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tres::core {

// Bad input from a user (command line, file): the message says what is wrong and what is allowed.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "WHAT 'PATH': the system's reason" for a failed system call (reads errno).
inline std::string system_error_text(const std::string& what, const std::string& path) {
  const char* reason = std::strerror(errno);
  std::string text = what;
  text.append(" '").append(path).append("': ").append(reason);
  return text;
}

}  // namespace tres::core
