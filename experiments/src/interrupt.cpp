#include "duet/experiments/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <cstring>

namespace duet::experiments {

namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM};
constexpr int kMaxChildren = 4096;

// Written by the handler or read by it: lock-free, async-signal-safe types only.
volatile sig_atomic_t g_signal = 0;
volatile sig_atomic_t g_worker = 0;
volatile sig_atomic_t g_children[kMaxChildren] = {};  // 0: a free slot

int g_depth = 0;
struct sigaction g_previous[2];

void onSignal(int sig) {
  if (g_signal != 0 && g_worker == 0) {  // the second: die now, as without a handler
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, nullptr);
    raise(sig);
    return;
  }
  g_signal = sig;
  for (int i = 0; i < kMaxChildren; ++i)
    if (const pid_t pid = g_children[i]; pid > 0) kill(pid, sig);
}

}  // namespace

Interrupted::Interrupted(int signal, const std::string& detail)
    : std::runtime_error("interrupted by " + signalName(signal) + (detail.empty() ? "" : ": " + detail)),
      signal_(signal) {}

std::string signalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

InterruptScope::InterruptScope() {
  if (g_depth++ > 0) return;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : kSignals) sigaddset(&sa.sa_mask, s);
  // SA_RESTART: no other system call sees EINTR (a blocked waitpid returns when the children
  // the handler signalled end).
  sa.sa_flags = SA_RESTART;
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &sa, &g_previous[i]);
}

InterruptScope::~InterruptScope() {
  if (--g_depth > 0) return;
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
}

int interruptSignal() { return g_signal; }

void throwIfInterrupted() {
  if (const int s = g_signal) throw Interrupted(s);
}

void registerChild(pid_t pid) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] == 0) {
      g_children[i] = pid;
      return;
    }
}

void unregisterChild(pid_t pid) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] == pid) g_children[i] = 0;
}

void becomeWorker() {
  g_worker = 1;
  for (int i = 0; i < kMaxChildren; ++i) g_children[i] = 0;
}

}  // namespace duet::experiments
