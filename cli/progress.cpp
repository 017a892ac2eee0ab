#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <streambuf>

namespace duet::cli {

namespace {

bool quiet_ = false;

/// A stream buffer that drops everything (info() under --quiet).
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

}  // namespace

void setQuiet(bool quiet) { quiet_ = quiet; }

bool isQuiet() { return quiet_; }

std::ostream& info() {
  static NullBuffer null_buffer;
  static std::ostream null_stream(&null_buffer);
  return quiet_ ? null_stream : std::cout;
}

ProgressLine::ProgressLine(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && !quiet_), tty_(isatty(STDERR_FILENO) == 1) {}

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!enabled_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int tenth = int(std::floor(10 * fraction));
  if (!tty_ && tenth <= last_tenth_) return;
  last_tenth_ = tenth;
  print(fraction, detail, false);
}

void ProgressLine::finish(const std::string& detail) {
  if (enabled_ && (tty_ || last_tenth_ < 10)) print(1.0, detail, true);
}

void ProgressLine::updateCount(int done, int total, int running, const std::string& what) {
  total_ = total;
  update(total > 0 ? double(done) / total : 1.0, std::to_string(done) + "/" + std::to_string(total) + " " + what +
                                                     ", " + std::to_string(running) + " running");
}

void ProgressLine::finishCount(const std::string& what) {
  finish(std::to_string(total_) + "/" + std::to_string(total_) + " " + what);
}

void ProgressLine::print(double fraction, const std::string& detail, bool last) {
  std::string line = label_ + " " + std::to_string(int(100 * fraction)) + "%";
  if (!detail.empty()) line += ", " + detail;
  if (tty_) {
    // Pad over a longer previous line; a terminal line ends only at the finish.
    const std::size_t width = line.size();
    line.append(last_width_ > width ? last_width_ - width : 0, ' ');
    last_width_ = width;
    std::cerr << '\r' << line << (last ? "\n" : "") << std::flush;
  } else {
    std::cerr << line << '\n' << std::flush;
  }
}

}  // namespace duet::cli
