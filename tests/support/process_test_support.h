#pragma once
// For the fault tests (test_interrupt.cpp): the duet CLI started in the background so that a
// test can signal it mid-run, the processes it forked, and a small tmpfs to fill. Linux only
// (/proc, mount(2)); the tmpfs needs root (CI runs as root).

#include <signal.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "support/duet_test_support.h"

namespace duet::test {

/// `duet ARGS...` running in a child process, stdout and stderr to files under a scratch folder.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args) : dir_("cli_bg") {
    const std::string out = (dir_.path() / "out").string(), err = (dir_.path() / "err").string();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) _exit(126);
      unsetenv("DISPLAY");
      std::vector<char*> argv = {const_cast<char*>(DUET_CLI)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(DUET_CLI, argv.data());
      _exit(127);
    }
  }
  ~CliProcess() {
    if (!reaped_) {  // a failed test: do not leave it running
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Whether it has exited (reaps it; the exit status is then code()).
  bool exited() {
    if (reaped_) return true;
    int ws = 0;
    if (waitpid(pid_, &ws, WNOHANG) != pid_) return false;
    record(ws);
    return true;
  }
  /// Waits for the exit; the exit code, or -1 if a signal killed it.
  int wait() {
    if (!reaped_) {
      int ws = 0;
      while (waitpid(pid_, &ws, 0) < 0 && errno == EINTR) {
      }
      record(ws);
    }
    return code_;
  }
  int code() const { return code_; }
  std::string out() const { return readText(dir_.path() / "out"); }
  std::string err() const { return readText(dir_.path() / "err"); }

 private:
  void record(int ws) {
    reaped_ = true;
    code_ = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  }
  TempDir dir_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int code_ = -1;
};

/// Polls `ready` every 5 ms until it holds; false if `proc` exits first (no timing assumption:
/// the caller's ctest TIMEOUT bounds a wait that never ends).
inline bool waitUntil(CliProcess& proc, const std::function<bool()>& ready) {
  for (;;) {
    if (ready()) return true;
    if (proc.exited()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

/// The processes whose parent is `pid` (from /proc/*/stat).
inline std::vector<pid_t> childrenOf(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto paren = line.rfind(')');  // "pid (comm) state ppid ..."
    if (paren == std::string::npos) continue;
    std::istringstream rest(line.substr(paren + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid) out.push_back(pid_t(std::stol(name)));
  }
  return out;
}

/// Whether `pid` is a live process: it exists and is not a zombie (a container's init may not
/// reap an orphan at once; a zombie runs nothing and holds nothing but its pid).
inline bool processAlive(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto paren = line.rfind(')');
  return paren == std::string::npos || paren + 2 >= line.size() || (line[paren + 2] != 'Z' && line[paren + 2] != 'X');
}

/// The entries of `dir` (recursively) whose name says they are a temporary: ".tmp" in the name
/// (".NAME.tmp", ".NAME.tmp.PID", ".NAME.tmp~HOST~PID~JOB") or ".old." (replaceFolder's).
inline std::vector<fs::path> temporariesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".old.") != std::string::npos) out.push_back(e.path());
  }
  return out;
}

/// A tmpfs of `bytes` mounted on a fresh folder, unmounted (and the folder removed) at scope
/// exit. @throws std::runtime_error naming mount(2)'s reason when it cannot be mounted (not root).
class TmpfsMount {
 public:
  explicit TmpfsMount(long bytes) : dir_(makeTempDir("tmpfs")) {
    const std::string opts = "size=" + std::to_string(bytes) + ",mode=0755";
    if (mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      std::error_code ec;
      fs::remove(dir_, ec);
      throw std::runtime_error("mount -t tmpfs -o " + opts + " tmpfs " + dir_.string() + ": " + why +
                               " (the disk-full tests need root)");
    }
  }
  ~TmpfsMount() {
    umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

/// Bytes free for an unprivileged writer on the file system of `dir`.
inline long freeBytes(const fs::path& dir) {
  struct statvfs s {};
  if (statvfs(dir.c_str(), &s) != 0) throw std::runtime_error("statvfs " + dir.string() + ": " + std::strerror(errno));
  return long(s.f_bavail) * long(s.f_frsize);
}

/// Writes `file` so that `bytes` (rounded down to a block) stay free on its file system.
inline void fillLeaving(const fs::path& file, long bytes) {
  const long fill = freeBytes(file.parent_path()) - bytes;
  if (fill <= 0) throw std::runtime_error("less than " + std::to_string(bytes) + " bytes free already");
  std::ofstream out(file, std::ios::binary);
  const std::string block(4096, 'x');
  for (long left = fill; left > 0; left -= long(block.size()))
    out.write(block.data(), std::streamsize(std::min<long>(left, long(block.size()))));
  if (!out.flush()) throw std::runtime_error("cannot write the filler " + file.string());
}

/// The blocks (bytes, each file rounded up to `block`) that the files under `dir` take.
inline long blockBytes(const fs::path& dir, long block = 4096) {
  long total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) total += (long(e.file_size()) + block - 1) / block * block;
  return total;
}

}  // namespace duet::test
