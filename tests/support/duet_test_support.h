#pragma once
// What several test files share: scratch folders, the duet CLI run as a child process with its
// output captured, reading files back, and the REEM-C model loaded once per test process.
// DUET_CLI (the built executable) and DUET_TEST_DATA come from tests/CMakeLists.txt.

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "duet/robot/robot.h"

namespace duet::test {

namespace fs = std::filesystem;

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A new empty folder under the system temp dir, named duet_<name>_XXXXXX; it stays.
inline fs::path makeTempDir(const std::string& name) {
  std::string pattern = (fs::temp_directory_path() / ("duet_" + name + "_XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp " + pattern + " failed");
  return pattern;
}

/// A new empty folder removed with its content at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& name = "test") : path_(makeTempDir(name)) {}
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CliRun {
  int code = -1;  ///< exit status, -1 if the CLI did not exit normally
  std::string out, err;
};

/// Runs `duet <shell_args>` (a shell fragment, e.g. "trial --signals HW --out /tmp/x"), with
/// DISPLAY unset (everything renders offscreen) and stdout and stderr captured.
inline CliRun runCliShell(const std::string& shell_args) {
  TempDir dir("cli");
  const fs::path out = dir.path() / "out", err = dir.path() / "err";
  const std::string command = "env -u DISPLAY " + shellQuote(DUET_CLI) + " " + shell_args + " > " +
                              shellQuote(out.string()) + " 2> " + shellQuote(err.string());
  const int rc = std::system(command.c_str());
  CliRun run;
  run.code = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  run.out = readText(out);
  run.err = readText(err);
  return run;
}

/// Runs `duet <args...>`, each argument quoted.
inline CliRun runCli(const std::vector<std::string>& args) {
  std::string fragment;
  for (const auto& a : args) fragment += (fragment.empty() ? "" : " ") + shellQuote(a);
  return runCliShell(fragment);
}

/// `a` followed by `more`: a command line with options added.
inline std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

/// duet's REEM-C model, loaded once (the model is immutable and shared between runs).
inline const std::shared_ptr<const robot::RobotModel>& reemc() {
  static const std::shared_ptr<const robot::RobotModel> model =
      robot::RobotModel::load(robot::defaultRobotUrdf());
  return model;
}

}  // namespace duet::test
