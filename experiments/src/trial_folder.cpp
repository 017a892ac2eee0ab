#include "duet/experiments/trial_folder.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "duet/experiments/interrupt.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

TrialRecord runTrialFolder(std::shared_ptr<const robot::RobotModel> model, TrialParams p, const std::string& dir,
                           const nlohmann::json& metrics_extra, const std::function<void(double)>& progress) {
  RobotFrames frames;
  recordFrames(p, frames);
  TrialRecord out;
  out.result = runTrial(model, p, progress);
  p.on_sample = nullptr;
  out.metrics = computeMetrics(out.result, p, frames);
  out.result.comfort_proxy = out.metrics.comfort_proxy;
  out.result.confidence_proxy = out.metrics.confidence_proxy;
  writeTrialFolder(out.result, p, model.get(), &out.metrics, metrics_extra, dir);
  return out;
}

namespace {

/// `dir` absolute, without "." or ".." parts or a trailing separator.
fs::path folderPath(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

bool isNonEmptyDirectory(const fs::path& d) {
  std::error_code ec;
  return fs::is_directory(d, ec) && !fs::is_empty(d, ec);
}

/// Removes the temporaries ".NAME.tmp.PID" and ".NAME.old.PID" beside `at` whose process is gone
/// (killed: SIGKILL, a second Ctrl-C, a power cut; processRunning, as for a sweep's temporaries).
/// A live PID's may be another run's: kept.
void removeDeadTemporaries(const fs::path& at) {
  const std::string stem = "." + at.filename().string();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(at.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    for (const char* kind : {".tmp.", ".old."}) {
      const std::string prefix = stem + kind;
      if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string pid = n.substr(prefix.size());
      if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
      if (!processRunning(std::stol(pid))) fs::remove_all(e.path(), ec);
    }
  }
}

[[noreturn]] void failNotEmpty(const std::string& dir) {
  failInput("--out", "'" + dir + "' is not empty (--force replaces it)");
}

}  // namespace

void requireOutputFolder(const std::string& dir, bool force) {
  if (dir.empty()) failInput("--out", "an output directory is required");
  requireWritableOutput(dir);
  // The new folder is made beside `dir`, so its parent must take it too.
  const fs::path parent = folderPath(dir).parent_path();
  std::error_code ec;
  if (fs::exists(dir, ec) && access(parent.c_str(), W_OK) != 0)
    failInput("--out", "'" + dir + "' cannot be replaced ('" + parent.string() + "' is not writable)");
  if (!force && isNonEmptyDirectory(dir)) failNotEmpty(dir);
}

void replaceFolder(const std::string& dir, bool force, const std::function<void(const std::string&)>& fill) {
  const fs::path at = folderPath(dir);
  const fs::path name = at.filename();
  const fs::path tmp = at.parent_path() / ("." + name.string() + ".tmp." + std::to_string(getpid()));
  const InterruptScope interrupts;  // a signal stops the run, which removes tmp below
  std::error_code ec;
  removeDeadTemporaries(at);
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  try {
    fill(tmp.string());
    throwIfInterrupted();  // one that came after the simulation: nothing half-done is kept
  } catch (...) {
    fs::remove_all(tmp, ec);
    // A failure after a signal is its consequence (ffmpeg killed by the terminal's SIGINT).
    if (const int sig = interruptSignal())
      throw Interrupted(sig, "nothing written to " + dir + "; run the same command again");
    throw;
  }
  if (isNonEmptyDirectory(at)) {
    if (!force) {
      fs::remove_all(tmp, ec);
      failNotEmpty(dir);
    }
    // Swap the two folders in one step, then remove the old one (now at tmp).
    if (renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, at.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(tmp, ec);
      return;
    }
    // A file system without RENAME_EXCHANGE: move the old folder aside first.
    const fs::path old = at.parent_path() / ("." + name.string() + ".old." + std::to_string(getpid()));
    fs::remove_all(old, ec);
    fs::rename(at, old);
    fs::rename(tmp, at);
    fs::remove_all(old, ec);
    return;
  }
  fs::rename(tmp, at, ec);  // onto an absent or empty directory
  if (ec) {
    fs::remove_all(tmp, ec);
    throw OutputError("cannot rename " + tmp.string() + " to " + at.string() + ": " + ec.message());
  }
}

}  // namespace duet::experiments
