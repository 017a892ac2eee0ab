// The machinery that sweeps and protocols share to write one folder from many processes
// (sweep.h): child processes, atomic folders and tables, temporaries that name their owner,
// and the folder's lock.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "duet/experiments/interrupt.h"
#include "duet/experiments/slurm.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace {

/// Passes `sig` on to every running child (again after the handler did: a child forked just
/// before it may have missed it; a repeated signal only sets the child's flag again).
void forwardSignal(const std::map<pid_t, std::size_t>& running, int sig) {
  for (const auto& [pid, task] : running) kill(pid, sig);
}

/// The forked child's part: runs the task and exits with its code, never returning.
[[noreturn]] void runChild(const std::function<int()>& task) {
  becomeWorker();
  int code = 1;
  try {
    code = task();
  } catch (const Interrupted& e) {  // the parent prints the one line
    code = e.exitCode();
  } catch (const InputError& e) {
    std::cerr << "duet: " << e.what() << "\n";
    code = 2;
  } catch (const RunFailure& e) {  // a full disk: the file and the reason
    std::cerr << "duet: " << e.what() << "\n";
    code = 1;
  } catch (const fs::filesystem_error& e) {  // the same from std::filesystem (a folder)
    std::cerr << "duet: " << e.what() << "\n";
    code = 1;
  } catch (const std::exception& e) {
    std::cerr << "duet: internal error: " << e.what() << "\n";
    code = 1;
  }
  std::cout.flush();
  std::cerr.flush();
  _exit(code);
}

}  // namespace

std::vector<int> runInChildren(const std::vector<std::function<int()>>& tasks, int jobs,
                               const std::function<void(int, int, int)>& progress) {
  const InterruptScope interrupts;
  jobs = std::max(1, jobs);
  std::vector<int> status(tasks.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int done = 0;
  const pid_t parent = getpid();
  auto report = [&] {
    if (progress) progress(done, int(tasks.size()), int(running.size()));
  };
  report();
  // After a signal: start nothing more, wait for the running children (they stop at their next
  // control period, removing their temporaries), then throw.
  while ((next < tasks.size() && !interruptSignal()) || !running.empty()) {
    while (next < tasks.size() && int(running.size()) < jobs && !interruptSignal()) {
      std::cout.flush();
      std::cerr.flush();
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);  // the parent died before prctl
        runChild(tasks[next]);
      }
      running[pid] = next++;
      registerChild(pid);
      if (const int sig = interruptSignal()) kill(pid, sig);  // came before registerChild
      report();
    }
    if (running.empty()) continue;
    int ws = 0;
    const pid_t pid = waitpid(-1, &ws, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    }
    if (const int sig = interruptSignal()) forwardSignal(running, sig);
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    unregisterChild(pid);
    status[it->second] = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
    running.erase(it);
    if (interruptSignal()) continue;  // a stopped child is not a task done
    ++done;
    report();
  }
  throwIfInterrupted();
  return status;
}

namespace {

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string ownJob() {
  const char* job = std::getenv("SLURM_JOB_ID");
  return job ? job : "";
}

constexpr const char* kTmpMark = ".tmp~";

}  // namespace

bool processRunning(long pid) {
  if (pid <= 0 || kill(pid_t(pid), 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  const auto paren = line.rfind(')');  // "pid (comm) state ...": comm may hold spaces
  const char state = paren != std::string::npos && paren + 2 < line.size() ? line[paren + 2] : '?';
  return state != 'Z' && state != 'X';
}

std::string TemporaryOwner::describe() const {
  return "host " + host + ", pid " + std::to_string(pid) + (job.empty() ? "" : ", job " + job);
}

std::string temporaryName(const std::string& path) {
  const fs::path p(path);
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (parent / ("." + p.filename().string() + kTmpMark + hostName() + "~" + std::to_string(getpid()) + "~" +
                    ownJob()))
      .string();
}

std::optional<TemporaryOwner> parseTemporaryName(const std::string& filename) {
  const auto mark = filename.find(kTmpMark);
  if (filename.empty() || filename[0] != '.' || mark == std::string::npos || mark < 2) return std::nullopt;
  std::vector<std::string> parts;
  std::stringstream ss(filename.substr(mark + std::strlen(kTmpMark)));
  std::string part;
  while (std::getline(ss, part, '~')) parts.push_back(part);
  if (!filename.empty() && filename.back() == '~') parts.push_back("");
  if (parts.size() != 3 || parts[0].empty()) return std::nullopt;
  char* end = nullptr;
  const long pid = std::strtol(parts[1].c_str(), &end, 10);
  if (pid <= 0 || *end != '\0') return std::nullopt;
  return TemporaryOwner{filename.substr(1, mark - 1), parts[0], parts[2], pid};
}

bool temporaryOwnerAlive(const TemporaryOwner& o) {
  const bool here = o.host == hostName();
  if (!o.job.empty() && o.job == ownJob()) return here && processRunning(o.pid);  // an earlier run of this job
  if (!o.job.empty()) {
    if (const auto active = slurmJobActive(o.job)) return *active;
  }
  if (here) return processRunning(o.pid);
  return true;  // another host and no job to ask: cannot tell
}

void removeStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto owner = parseTemporaryName(e.path().filename().string());
    if (!owner || temporaryOwnerAlive(*owner)) continue;
    fs::remove_all(e.path(), ec);
  }
}

bool writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string&)>& fill) {
  const fs::path target(dir);
  const fs::path tmp = temporaryName(dir);
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    fill(tmp.string());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);  // fails if target exists and is not empty
  if (ec) {
    fs::remove_all(tmp, ec);
    if (fs::exists(target)) return false;
    throw OutputError("cannot rename " + tmp.string() + " to " + target.string() + ": " + ec.message());
  }
  return true;
}

void writeSharedFile(const std::string& path, const std::string& text) {
  const std::string tmp = temporaryName(path);
  writeWholeFile(tmp, text);
  renameOrRemove(tmp, path);
}

FolderLock::Mode lockModeFor(const Shard& shard) {
  return shard.count == 1 ? FolderLock::Mode::whole : FolderLock::Mode::shard;
}

FolderLock::FolderLock(const std::string& dir, Mode mode, const Shard& shard) {
  auto take = [&](const fs::path& file, int op, const std::string& held_by) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError("--out: cannot open the lock " + file.string() + ": " + std::strerror(errno));
    fds_.push_back(fd);
    if (flock(fd, op | LOCK_NB) != 0)
      throw InputError("--out: '" + dir + "' is in use by " + held_by + " (" + file.string() + ")");
  };
  try {
    const fs::path whole = fs::path(dir) / ".lock";
    if (mode == Mode::whole) {
      take(whole, LOCK_EX, "another duet run");
    } else {
      take(whole, LOCK_SH, "a whole (unsharded) duet run");
      if (mode == Mode::shard) {
        const std::string name = ".lock." + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
        take(fs::path(dir) / name, LOCK_EX, "another duet run of shard " + std::to_string(shard.index) + "/" +
                                                std::to_string(shard.count));
      }
    }
  } catch (...) {
    for (int fd : fds_) ::close(fd);
    throw;
  }
}

FolderLock::~FolderLock() {
  for (int fd : fds_) ::close(fd);
}

void createOutputFolder(const std::string& out) {
  const fs::path dir(out);
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("--out: '" + out + "' is not a directory");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError("--out: cannot create '" + out + "'");
  if (access(dir.c_str(), W_OK) != 0) throw InputError("--out: '" + out + "' is not writable");
}

bool holdsOnlyLocks(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(".lock", 0) != 0) return false;
  return true;
}

}  // namespace duet::experiments
