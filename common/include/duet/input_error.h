#pragma once
#include <stdexcept>
#include <string>

namespace duet {

/// Bad user input: a file, option, key or value that cannot be used. The message is one line
/// and names the offending file, element, key or value. The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace duet
