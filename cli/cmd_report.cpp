// duet report DIR: the study's analyses (python/duet_analysis, python/README.md) on a protocol
// folder, run as `python3 -m duet_analysis.report -- DIR` in a child process (posix_spawn, an
// argument vector: no shell sees DIR). The interpreter and the package's directory are fixed
// when duet is configured (cli/CMakeLists.txt).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "command.h"
#include "duet/input_error.h"

#ifndef DUET_PYTHON_EXECUTABLE
#error "cli/CMakeLists.txt must define DUET_PYTHON_EXECUTABLE (empty when no interpreter was found)"
#endif
#ifndef DUET_SOURCE_PYTHON_DIR
#error "cli/CMakeLists.txt must define DUET_SOURCE_PYTHON_DIR and DUET_INSTALL_PYTHON_DIR"
#endif

extern char** environ;

namespace duet::cli {

namespace {

namespace fs = std::filesystem;

/// The directory holding duet_analysis/: the source tree's (build-tree runs need no install),
/// else the installed copy. @throws std::runtime_error if neither has it.
std::string analysisPackageDir() {
  for (const char* dir : {DUET_SOURCE_PYTHON_DIR, DUET_INSTALL_PYTHON_DIR})
    if (fs::exists(fs::path(dir) / "duet_analysis" / "report.py")) return dir;
  throw std::runtime_error(std::string("report: the analysis package duet_analysis is in neither ") +
                           DUET_SOURCE_PYTHON_DIR + " nor " + DUET_INSTALL_PYTHON_DIR);
}

/// The environment with the package on PYTHONPATH, no bytecode written into it, and
/// matplotlib's file-only backend.
std::vector<std::string> childEnvironment(const std::string& package_dir) {
  std::vector<std::string> env;
  std::string python_path = package_dir;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (kv.rfind("PYTHONPATH=", 0) == 0) {
      if (kv.size() > 11) python_path += ":" + kv.substr(11);
    } else if (kv.rfind("PYTHONDONTWRITEBYTECODE=", 0) != 0 && kv.rfind("MPLBACKEND=", 0) != 0) {
      env.push_back(kv);
    }
  }
  env.push_back("PYTHONPATH=" + python_path);
  env.push_back("PYTHONDONTWRITEBYTECODE=1");
  env.push_back("MPLBACKEND=Agg");
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& v) {
  std::vector<char*> p;
  for (auto& s : v) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

struct ChildResult {
  int status = 0;    ///< waitpid's
  std::string err;   ///< everything the child wrote on stderr
};

/// Runs argv with env, stdout discarded, stderr captured. @throws std::runtime_error if it cannot start.
ChildResult spawnCapturingStderr(std::vector<std::string> argv, std::vector<std::string> env) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("report: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  auto args = pointers(argv);
  auto envp = pointers(env);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error("report: cannot run " + argv[0] + ": " + std::strerror(rc));
  }
  ChildResult r;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) r.err.append(buf, std::size_t(n));
    else if (n == 0 || errno != EINTR) break;
  }
  close(fds[0]);
  while (waitpid(pid, &r.status, 0) < 0 && errno == EINTR) {
  }
  return r;
}

/// The last non-empty line of s, without the analysis's own "duet_analysis.report: " prefix.
std::string lastLine(const std::string& s) {
  const std::size_t end = s.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const std::size_t start = s.rfind('\n', end);
  const std::size_t from = start == std::string::npos ? 0 : start + 1;
  const std::string line = s.substr(from, end + 1 - from), prefix = "duet_analysis.report: ";
  return line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : line;
}

}  // namespace

int runAnalysisReport(const std::string& dir) {
  if (!fs::is_directory(dir)) failInput("DIR", "'" + dir + "' is not a directory");
  const std::string python = DUET_PYTHON_EXECUTABLE;
  if (python.empty())
    throw std::runtime_error("report: no Python 3 interpreter was found when duet was configured "
                             "(cmake -DPython3_EXECUTABLE=...; python/README.md lists the packages)");
  const std::string package = analysisPackageDir();
  const ChildResult r =
      spawnCapturingStderr({python, "-m", "duet_analysis.report", "--", dir}, childEnvironment(package));
  const int code = WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1;
  if (code == 2) throw InputError("report: " + lastLine(r.err));  // the analysis's one-line message
  std::cerr << r.err;  // warnings, or a traceback
  if (code != 0)
    throw std::runtime_error("report: " + python + " -m duet_analysis.report " +
                             (code < 0 ? "was killed by signal " + std::to_string(WTERMSIG(r.status))
                                       : "exited with status " + std::to_string(code)));
  std::cout << "report: " << (fs::path(dir) / "report.md").string() << "\n";
  return 0;
}

void addReportCommand(CLI::App& app, CommandList& commands) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("report", "the study's analyses of a protocol folder: DIR/report.md (python/README.md)");
  cmd->add_option("DIR", *dir, "a `duet protocol --out` folder")->required();
  commands.push_back({cmd, [dir] { return runAnalysisReport(*dir); }});
}

}  // namespace duet::cli
