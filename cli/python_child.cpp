#include "python_child.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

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
std::string analysisPackageDir(const std::string& command) {
  for (const char* dir : {DUET_SOURCE_PYTHON_DIR, DUET_INSTALL_PYTHON_DIR})
    if (fs::exists(fs::path(dir) / "duet_analysis" / "__init__.py")) return dir;
  throw std::runtime_error(command + ": the analysis package duet_analysis is in neither " +
                           DUET_SOURCE_PYTHON_DIR + " nor " + DUET_INSTALL_PYTHON_DIR);
}

/// The environment with the package first on PYTHONPATH, no bytecode written into it, and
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
  int status = 0;        ///< waitpid's
  std::string out, err;  ///< everything the child wrote on stdout and stderr
};

/// Runs argv with env, stdout and stderr captured (both drained together: a child filling one
/// pipe while we block on the other would deadlock). @throws std::runtime_error if it cannot start.
ChildResult spawnCapturing(const std::string& command, std::vector<std::string> argv, std::vector<std::string> env) {
  int out[2], err[2];
  if (pipe(out) != 0) throw std::runtime_error(command + ": pipe: " + std::strerror(errno));
  if (pipe(err) != 0) {
    close(out[0]), close(out[1]);
    throw std::runtime_error(command + ": pipe: " + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, err[1], STDERR_FILENO);
  for (int fd : {out[0], out[1], err[0], err[1]}) posix_spawn_file_actions_addclose(&fa, fd);
  auto args = pointers(argv);
  auto envp = pointers(env);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]), close(err[1]);
  if (rc != 0) {
    close(out[0]), close(err[0]);
    throw std::runtime_error(command + ": cannot run " + argv[0] + ": " + std::strerror(rc));
  }
  ChildResult r;
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, std::size_t(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;  // poll ignores negative descriptors
        --open_fds;
      }
    }
  }
  for (const auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  while (waitpid(pid, &r.status, 0) < 0 && errno == EINTR) {
  }
  return r;
}

/// The last non-empty line of s, without the package's own "duet_analysis.MODULE: " prefix.
std::string lastLine(const std::string& s, const std::string& module) {
  const std::size_t end = s.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const std::size_t start = s.rfind('\n', end);
  const std::size_t from = start == std::string::npos ? 0 : start + 1;
  const std::string line = s.substr(from, end + 1 - from), prefix = "duet_analysis." + module + ": ";
  return line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : line;
}

}  // namespace

PythonModuleOutput runAnalysisModule(const std::string& command, const std::string& module,
                                     const std::vector<std::string>& args) {
  const std::string python = DUET_PYTHON_EXECUTABLE;
  if (python.empty())
    throw std::runtime_error(command + ": no Python 3 interpreter was found when duet was configured "
                             "(cmake -DPython3_EXECUTABLE=...; python/README.md lists the packages)");
  std::vector<std::string> argv = {python, "-m", "duet_analysis." + module};
  argv.insert(argv.end(), args.begin(), args.end());
  const ChildResult r = spawnCapturing(command, argv, childEnvironment(analysisPackageDir(command)));
  const int code = WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1;
  if (code == 2) throw InputError(command + ": " + lastLine(r.err, module));  // the package's one-line message
  std::cerr << r.err;  // warnings, or a traceback
  if (code != 0)
    throw std::runtime_error(command + ": " + python + " -m duet_analysis." + module + " " +
                             (code < 0 ? "was killed by signal " + std::to_string(WTERMSIG(r.status))
                                       : "exited with status " + std::to_string(code)));
  return {r.out};
}

}  // namespace duet::cli
