#pragma once
// SIGINT and SIGTERM during a run (docs/reliability.md "Interrupted runs"): the first signal only
// sets a flag (the handler does no other work but pass the signal on to the runner's child
// processes); the trial loop and the runner's wait loop check it and throw Interrupted, whose
// unwinding removes the temporaries and releases the locks; the command exits 128 + signal. A
// second signal to the top process kills it at once (its children die with it: PR_SET_PDEATHSIG;
// a rerun removes what they leave).

#include <sys/types.h>

#include <stdexcept>
#include <string>

namespace duet::experiments {

/// A run stopped by SIGINT or SIGTERM. what(): "interrupted by SIGINT" and, when given, ": " and
/// what was finished and how to resume.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& detail = "");
  int signal() const { return signal_; }
  /// The process's exit code for it: 128 + the signal (130 SIGINT, 143 SIGTERM).
  int exitCode() const { return 128 + signal_; }

 private:
  int signal_;
};

/// "SIGINT", "SIGTERM" or "signal N".
std::string signalName(int signal);

/// While one lives (nested ones share it), SIGINT and SIGTERM set the flag instead of killing
/// the process; the outermost restores the dispositions it found. The first in a process clears
/// the flag (a forked child keeps its parent's: it is inside the parent's scope).
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// The signal that arrived inside an InterruptScope, or 0.
int interruptSignal();

/// @throws Interrupted if a signal arrived.
void throwIfInterrupted();

/// The runner's children (runInChildren): the handler passes the signal on to each registered
/// pid, so that a parent blocked in waitpid() sees them end. Registering past the table's size
/// (4096) is ignored: the runner also passes the signal on after each waitpid().
void registerChild(pid_t pid);
void unregisterChild(pid_t pid);

/// Called in a forked runner child: it has no children of its own, and a repeated signal (the
/// terminal's to the process group and the parent's forwarded one) only sets the flag again.
void becomeWorker();

}  // namespace duet::experiments
