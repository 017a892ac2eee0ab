// Interrupted runs and a full disk (docs/reliability.md, issue 22 item 3): SIGINT or SIGTERM to
// a trial, a sweep or a protocol stops it with exit 130 / 143 and one line, no child process
// left and no temporary; a full disk fails the write with one line naming the file and the
// reason, exit 1, and no partial folder. Either way, the same command run again completes and
// its tables equal an uninterrupted run's. The signals come when the run is known to be mid-way
// (its temporary exists, or some points are finished and children run), never after a delay.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "support/duet_test_support.h"
#include "support/process_test_support.h"

namespace {

namespace fs = std::filesystem;
using duet::test::CliProcess;
using duet::test::CliRun;
using duet::test::readText;
using duet::test::runCli;
using duet::test::with;
using duet::test::TempDir;

std::string lastLine(std::string t) {
  if (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

/// The error lines ("duet: ...") of a run's stderr (the rest are progress lines).
int errorLines(const std::string& err) {
  int n = 0;
  for (std::size_t at = err.find("duet: "); at != std::string::npos; at = err.find("duet: ", at + 1)) ++n;
  return n;
}

/// The folders NAME under `dir` with their metrics.json: finished points or runs.
int finishedIn(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) n += fs::exists(e.path() / "metrics.json");
  return n;
}

bool isEmptyDir(const fs::path& dir) { return fs::is_directory(dir) && fs::is_empty(dir); }

/// The number in the first group of `re` matched against the whole `line`; -1 if no match.
int matchedCount(const std::string& line, const std::string& re) {
  std::smatch m;
  return std::regex_match(line, m, std::regex(re)) ? std::stoi(m[1]) : -1;
}

/// Signals `proc` once `ready` holds and its children (those it forked) are running; returns
/// them. Fails the test if it ended first.
std::vector<pid_t> signalMidRun(CliProcess& proc, int sig, const std::function<bool()>& ready) {
  std::vector<pid_t> children;
  const bool mid = duet::test::waitUntil(proc, [&] {
    if (!ready()) return false;
    children = duet::test::childrenOf(proc.pid());
    return !children.empty();
  });
  EXPECT_TRUE(mid) << "it ended before it could be signalled: " << proc.err();
  if (mid) kill(proc.pid(), sig);
  return children;
}

TEST(FaultsInterrupt, TrialStopsOnSigintAndSigtermLeavingNothing) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
    SCOPED_TRACE(name);
    TempDir root("interrupt_trial");
    const fs::path out = root.path() / "trial";
    // 60 s of walking: about 3 s of CPU here, far longer than the wait for its temporary.
    CliProcess trial({"trial", "--signals", "HW", "--duration", "60", "--out", out.string()});
    // The temporary (".trial.tmp.PID") exists from the start of the simulation to the rename.
    const bool running = duet::test::waitUntil(trial, [&] { return !isEmptyDir(root.path()); });
    ASSERT_TRUE(running) << "the trial ended before it could be signalled: " << trial.err();
    kill(trial.pid(), sig);
    EXPECT_EQ(trial.wait(), 128 + sig) << trial.err();
    EXPECT_EQ(lastLine(trial.err()),
              "duet: interrupted by " + name + ": nothing written to " + out.string() + "; run the same command again");
    EXPECT_EQ(errorLines(trial.err()), 1) << trial.err();
    EXPECT_TRUE(isEmptyDir(root.path())) << "left behind: no output folder, no temporary";
  }
}

TEST(FaultsInterrupt, TheRerunRemovesAKilledTrialsTemporary) {
  // What a trial killed outright (SIGKILL, a second Ctrl-C) leaves: ".NAME.tmp.PID" of a dead
  // PID (a reaped child's). A live PID's (this process's) may be another run's: it stays.
  TempDir root("killed_trial");
  const fs::path out = root.path() / "trial";
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const fs::path dead = root.path() / (".trial.tmp." + std::to_string(child));
  const fs::path live = root.path() / (".trial.tmp." + std::to_string(getpid()));
  for (const auto& d : {dead, live}) {
    fs::create_directories(d);
    std::ofstream(d / "timeseries.csv") << "t\n";
  }
  const CliRun run = runCli({"trial", "--signals", "HW", "--duration", "1", "--out", out.string()});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

TEST(FaultsInterrupt, SweepSigintStopsItsChildrenAndTheRerunCompletesIt) {
  TempDir root("interrupt_sweep");
  const fs::path whole = root.path() / "whole", cut = root.path() / "cut";
  // Six points of 10 s (about 0.6 s of CPU each), two at a time.
  const std::vector<std::string> sweep = {"sweep", "--signals", "HW", "--grid", "signal.f_d=0:1:6", "--set",
                                          "trial.duration_s=10", "--jobs", "2", "--out"};
  const CliRun ref = runCli(with(sweep, {whole.string()}));
  ASSERT_EQ(ref.code, 0) << ref.err;

  CliProcess run(with(sweep, {cut.string()}));
  const auto children = signalMidRun(run, SIGINT, [&] { return finishedIn(cut) >= 1; });
  ASSERT_FALSE(children.empty());
  EXPECT_EQ(run.wait(), 130) << run.err();
  const int finished = matchedCount(
      lastLine(run.err()), "duet: interrupted by SIGINT: ([0-9]+) of 6 points finished; run the same command again to resume");
  EXPECT_EQ(finished, finishedIn(cut)) << run.err();
  EXPECT_LT(finished, 6);
  for (pid_t child : children) EXPECT_FALSE(duet::test::processAlive(child)) << "child " << child << " survived";
  EXPECT_EQ(duet::test::temporariesIn(cut), std::vector<fs::path>{});
  for (const auto& e : fs::directory_iterator(cut)) {  // a point folder is a finished point
    if (e.path().filename().string().rfind("point_", 0) == 0) {
      EXPECT_TRUE(fs::exists(e.path() / "metrics.json")) << e.path();
    }
  }

  const CliRun again = runCli(with(sweep, {cut.string()}));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find(std::to_string(finished) + " already done, " + std::to_string(6 - finished) + " run"),
            std::string::npos)
      << again.out;
  EXPECT_EQ(readText(cut / "sweep.csv"), readText(whole / "sweep.csv"));
}

TEST(FaultsInterrupt, ProtocolSigtermStopsItsChildrenAndTheRerunCompletesIt) {
  TempDir root("interrupt_protocol");
  const fs::path whole = root.path() / "whole", cut = root.path() / "cut";
  // Two participants: 26 distinct trials of 3 s (about 0.25 s of CPU each), two at a time.
  const std::vector<std::string> protocol = {"protocol", "--participants", "2", "--seed", "3", "--set",
                                             "trial.duration_s=3", "--jobs", "2", "--no-report", "--out"};
  const CliRun ref = runCli(with(protocol, {whole.string()}));
  ASSERT_EQ(ref.code, 0) << ref.err;
  const int runs = finishedIn(whole / "runs");

  CliProcess run(with(protocol, {cut.string()}));
  const auto children = signalMidRun(run, SIGTERM, [&] { return finishedIn(cut / "runs") >= 2; });
  ASSERT_FALSE(children.empty());
  EXPECT_EQ(run.wait(), 143) << run.err();
  const int finished = matchedCount(lastLine(run.err()), "duet: interrupted by SIGTERM: ([0-9]+) of " +
                                                             std::to_string(runs) +
                                                             " distinct trials finished; run the same command again to resume");
  EXPECT_EQ(finished, finishedIn(cut / "runs")) << run.err();
  EXPECT_LT(finished, runs);
  for (pid_t child : children) EXPECT_FALSE(duet::test::processAlive(child)) << "child " << child << " survived";
  EXPECT_EQ(duet::test::temporariesIn(cut), std::vector<fs::path>{});
  EXPECT_FALSE(fs::exists(cut / "trials.csv"));  // the tables need every trial

  const CliRun again = runCli(with(protocol, {cut.string()}));
  ASSERT_EQ(again.code, 0) << again.err;
  for (const char* f : {"trials.csv", "signals.csv", "participants.csv", "protocol.json"})
    EXPECT_EQ(readText(cut / f), readText(whole / f)) << f;
}

TEST(FaultsDiskFull, TrialThatDoesNotFitFailsWithOneLineAndLeavesNothing) {
  // 64 KiB: a 2 s trial's folder takes about 130 KB (timeseries.csv alone 100 KB).
  duet::test::TmpfsMount disk(64 * 1024);
  const fs::path out = disk.path() / "trial";
  const CliRun run = runCli({"trial", "--signals", "HW", "--duration", "2", "--out", out.string()});
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_TRUE(std::regex_match(lastLine(run.err), std::regex("duet: cannot write " + disk.path().string() +
                                                             "/\\S+: No space left on device")))
      << run.err;
  EXPECT_EQ(errorLines(run.err), 1) << run.err;
  EXPECT_TRUE(isEmptyDir(disk.path())) << "a partial folder or a temporary was left";
}

TEST(FaultsDiskFull, SweepKeepsItsFinishedPointsAndTheRerunCompletesWhenSpaceReturns) {
  TempDir root("diskfull_sweep");
  const fs::path whole = root.path() / "whole";
  const std::vector<std::string> sweep = {"sweep", "--signals", "HW", "--grid", "signal.f_d=0:1:4", "--set",
                                          "trial.duration_s=1", "--jobs", "1", "--out"};
  const CliRun ref = runCli(with(sweep, {whole.string()}));
  ASSERT_EQ(ref.code, 0) << ref.err;
  const long point = duet::test::blockBytes(whole / "point_0000");

  // Room for sweep.json and two and a half points (the points differ by a few numbers' digits,
  // far less than half a point): two fit, the third fills the disk.
  duet::test::TmpfsMount disk(4 * 1024 * 1024);
  const fs::path filler = disk.path() / "filler", out = disk.path() / "sweep";
  const long definition = (long(fs::file_size(whole / "sweep.json")) / 4096 + 1) * 4096;
  duet::test::fillLeaving(filler, definition + 2 * point + point / 2);
  const CliRun full = runCli(with(sweep, {out.string()}));
  EXPECT_EQ(full.code, 1) << full.err;
  EXPECT_NE(full.err.find("duet: cannot write " + out.string() + "/.point_0002"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find(": No space left on device\n"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("duet: sweep: point_0002 failed (exit 1); no folder"), std::string::npos) << full.err;
  EXPECT_EQ(finishedIn(out), 2);
  for (const char* p : {"point_0000", "point_0001"})  // intact: as the uninterrupted run's
    for (const char* f : {"metrics.json", "timeseries.csv", "events.csv"})
      EXPECT_EQ(readText(out / p / f), readText(whole / p / f)) << p << "/" << f;
  EXPECT_FALSE(fs::exists(out / "point_0002"));
  EXPECT_FALSE(fs::exists(out / "point_0003"));
  EXPECT_EQ(duet::test::temporariesIn(out), std::vector<fs::path>{});

  fs::remove(filler);  // space returns
  const CliRun again = runCli(with(sweep, {out.string()}));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("2 already done, 2 run"), std::string::npos) << again.out;
  EXPECT_EQ(readText(out / "sweep.csv"), readText(whole / "sweep.csv"));
}

}  // namespace
