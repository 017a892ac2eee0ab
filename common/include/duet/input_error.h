#pragma once
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace duet {

/// Bad user input: a file, option, key or value that cannot be used. The message is one line
/// and names the offending file, element, key or value. The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A number as error messages show it (6 significant digits).
inline std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Throws InputError("KEY: WHAT").
[[noreturn]] inline void failInput(const std::string& key, const std::string& what) {
  throw InputError(key + ": " + what);
}

/// @throws InputError("KEY: nan is not a finite number") unless v is finite.
inline void requireFinite(const std::string& key, double v) {
  if (!std::isfinite(v)) failInput(key, formatNumber(v) + " is not a finite number");
}

}  // namespace duet
