#pragma once
// One progress line on stderr for long runs. On a terminal it is rewritten in place; elsewhere (a
// log file, CI) it prints a new line only each time the done fraction passes another tenth, so
// logs stay readable instead of holding thousands of carriage returns. And --quiet: no progress
// and no information lines (errors still go to stderr; a command's product, such as `duet
// config`'s listing or `duet model --json`, still goes to stdout).

#include <ostream>
#include <string>

namespace duet::cli {

/// --quiet for the whole process (main sets it once after parsing).
void setQuiet(bool quiet);
bool isQuiet();
/// Where information lines go: std::cout, or a stream that drops them under --quiet.
std::ostream& info();

class ProgressLine {
 public:
  /// `label` starts every line ("walking", "sweep: ..."); nothing is printed when !enabled or
  /// under --quiet.
  explicit ProgressLine(std::string label, bool enabled = true);
  /// fraction in [0, 1]; `detail` follows the percentage (e.g. "3 running").
  void update(double fraction, const std::string& detail = "");
  /// The 100 % line, ended with a newline (off a terminal, unless update() printed 100 %).
  void finish(const std::string& detail = "");
  /// For job pools: "done/total <what>, running running"; finishCount() ends with the last total.
  void updateCount(int done, int total, int running, const std::string& what);
  void finishCount(const std::string& what);

 private:
  void print(double fraction, const std::string& detail, bool last);
  std::string label_;
  bool enabled_, tty_;
  int last_tenth_ = -1;
  std::size_t last_width_ = 0;
  int total_ = 0;
};

}  // namespace duet::cli
