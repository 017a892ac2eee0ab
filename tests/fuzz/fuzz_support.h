#pragma once
// What every libFuzzer harness shares (tests/fuzz/README.md). The contract: duet::InputError is
// the expected outcome for bad input and is swallowed; any other exception escapes and aborts
// (a finding), as do crashes, sanitizer reports and hangs (scripts/fuzz.sh's -timeout).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "duet/input_error.h"

namespace duet::fuzz {

inline std::string asText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A per-process scratch file for readers that take a path (YAML::LoadFile, the sweep's
/// readers); rewritten for every input. In $TMPDIR (or /tmp), named by the process id so that
/// parallel fuzzing jobs do not share one.
inline std::string scratchFile(const std::string& text, const char* suffix) {
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path path = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                     ("duet-fuzz-" + std::to_string(getpid()) + suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path.string();
}

/// The text split at lines that hold only "%%": the parts of a multi-part input.
inline std::vector<std::string> splitParts(const std::string& text) {
  std::vector<std::string> parts(1);
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = text.substr(at, nl - at);
    if (line == "%%")
      parts.emplace_back();
    else
      parts.back() += line + (nl < text.size() ? "\n" : "");
    at = nl + 1;
  }
  return parts;
}

/// The lines of `text` (without their '\n').
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) nl = text.size();
    out.push_back(text.substr(at, nl - at));
    at = nl + 1;
  }
  return out;
}

}  // namespace duet::fuzz

/// Runs the statements given, swallowing duet::InputError only.
#define DUET_FUZZ_EXPECT_INPUT_ERROR(...) \
  try {                                    \
    __VA_ARGS__;                           \
  } catch (const duet::InputError&) {      \
  }
