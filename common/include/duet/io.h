#pragma once
// Text files and numbers as every output of duet writes and reads them: one place for the
// atomic write, the CSV field, the number parser and the number formats.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "duet/input_error.h"

namespace duet {

/// Significant digits of the numbers in timeseries.csv, events.csv and the study tables
/// (a double's 17 are noise at the figures' precision; 9 round-trip a float).
inline constexpr int kCsvDigits = 9;
/// Significant digits of the grid values a sweep hands to the configuration.
inline constexpr int kGridDigits = 10;
/// Significant digits of the resolved configuration's values (summary.json "config").
inline constexpr int kConfigDigits = 12;

/// `v` in printf's %.{digits}g (what an ostream with precision(digits) writes), in the C
/// locale: std::to_chars is specified to give printf's text, without its locale and format
/// parsing (most of the cost of writing a trial's timeseries.csv).
inline std::string formatSignificant(double v, int digits) {
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  return std::string(buf, r.ptr);
}

/// A CSV field (RFC 4180): quoted, with its quotes doubled, if it holds a comma, quote or newline.
inline std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// The whole text `text` as a finite number. @throws InputError("WHAT: 'TEXT' is not a number")
/// (or "... is not a finite number"), WHAT naming the key or option.
inline double parseNumber(const std::string& what, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError(what + ": '" + text + "' is not a number");
  }
  if (used != text.size()) throw InputError(what + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw InputError(what + ": '" + text + "' is not a finite number");
  return v;
}

/// A run that failed for a reason that is not a bug of duet's (a full disk, a protocol's trial
/// that failed and said why on its own line). One line; the CLI exits 1 without "internal error".
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that could not be written: a full disk (ENOSPC), a short write, a failed close or
/// rename. what() is one line naming the file and the system's reason, e.g.
/// "cannot write /out/.trial.tmp.7/timeseries.csv: No space left on device". A run that meets
/// one exits 1 (docs/reliability.md "Disk full").
class OutputError : public RunFailure {
 public:
  using RunFailure::RunFailure;
};

/// Writes all of `text` to the open descriptor `fd`, repeating after a short write or EINTR.
/// Returns 0, or the errno of the write that failed (ENOSPC when a write took no byte of a
/// non-empty buffer: no room).
inline int writeAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    p += n;
    left -= std::size_t(n);
  }
  return 0;
}

/// Writes all of `text` to `path` (created or truncated) with write(2), repeated after a short
/// write, and closes it, checking each step (NFS reports some errors at close only). A failure
/// removes the partial file. @throws OutputError naming `path` and the errno text.
inline void writeWholeFile(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot write " + path.string() + ": " + std::strerror(errno));
  int err = writeAll(fd, text);
  if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
  if (err != 0) {
    ::unlink(path.c_str());
    throw OutputError("cannot write " + path.string() + ": " + std::strerror(err));
  }
}

/// Appends `text` (a line of a log such as a Slurm folder's jobs.tsv) to `path`, created if
/// absent. A failed write cuts the file back to its old end, so no half line stays.
/// @throws OutputError naming `path` and the errno text.
inline void appendToFile(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot write " + path.string() + ": " + std::strerror(errno));
  const off_t end = ::lseek(fd, 0, SEEK_END);
  int err = writeAll(fd, text);
  // Cut back to the old end: no half line. Should the cut fail too, the log's reader skips a
  // line it cannot parse.
  [[maybe_unused]] const bool cut = err == 0 || end < 0 || ::ftruncate(fd, end) == 0;
  if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
  if (err != 0) throw OutputError("cannot write " + path.string() + ": " + std::strerror(err));
}

/// Renames `from` onto `to`; on failure removes `from`. @throws OutputError naming both.
inline void renameOrRemove(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (!ec) return;
  std::error_code ignored;
  std::filesystem::remove_all(from, ignored);
  throw OutputError("cannot rename " + from.string() + " to " + to.string() + ": " + ec.message());
}

/// Writes `text` to a hidden sibling (".NAME.tmp") and renames it onto `path`, so that a reader
/// never sees a partial file and a failed write leaves none behind (`path` stays as it was).
/// @throws OutputError naming the file and the reason (writeWholeFile).
inline void writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  writeWholeFile(tmp, text);
  renameOrRemove(tmp, path);
}

/// The whole file as text ("" if it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace duet
