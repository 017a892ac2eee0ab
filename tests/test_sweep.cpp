// duet sweep: grid parsing, a killed and resumed sweep equals an uninterrupted one, the cue
// physics along the grid, bad input (exit 2, one line naming it, no output folder), the
// folder's lock, temporaries that name their owner, and tables safe against concurrent writers.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "duet/experiments/config.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"

#include "support/duet_test_support.h"

namespace {

namespace fs = std::filesystem;
using namespace duet::experiments;

using duet::test::CliRun;
using duet::test::readText;
using duet::test::runCli;
using duet::test::with;
fs::path tempDir(const std::string& name) { return duet::test::makeTempDir(name); }

/// The robot alone (once the follower model has its trial.partner key, say so).
std::vector<std::string> robotAlone() {
  if (resolvedConfig(defaultTrialParams()).count("trial.partner")) return {"--set", "trial.partner=none"};
  return {};
}

const std::vector<std::string> kGrid = [] {
  std::vector<std::string> g = {"sweep", "--signals", "HW+HD", "--grid", "signal.f_d=0:3:4",
                                "--grid", "signal.delta_d=0:0.1:4", "--set", "trial.duration_s=3"};
  for (const auto& a : robotAlone()) g.push_back(a);
  return g;
}();

int finishedPoints(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("point_", 0) == 0) ++n;
  return n;
}

TEST(Sweep, GridAndShardParsing) {
  const GridAxis a = parseGridAxis("signal.f_d=0:3:4");
  EXPECT_EQ(a.key, "signal.f_d");
  EXPECT_EQ(a.values(), (std::vector<std::string>{"0", "1", "2", "3"}));
  EXPECT_EQ(parseGridAxis("x=0.5:0.5:1").values(), std::vector<std::string>{"0.5"});
  EXPECT_THROW(parseGridAxis("signal.f_d=0:3"), duet::InputError);
  EXPECT_THROW(parseGridAxis("signal.f_d=0:3:2.5"), duet::InputError);
  EXPECT_THROW(parseGridAxis("signal.f_d=nan:3:2"), duet::InputError);
  const Shard s = parseShard("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  EXPECT_THROW(parseShard("3/3"), duet::InputError);
  SweepSpec spec;
  spec.signals = "HD";
  spec.grid = {parseGridAxis("signal.f_d=0:1:2"), parseGridAxis("signal.delta_d=0:0.1:3")};
  const auto points = expandSweep(spec);
  ASSERT_EQ(points.size(), 6u);
  // First axis slowest.
  EXPECT_EQ(points[4].values[0].second, "1");
  EXPECT_EQ(points[4].values[1].second, "0.05");
  EXPECT_DOUBLE_EQ(points[4].params.leading->delta_d_m, 0.05);
  EXPECT_EQ(points[5].name, "point_0005");
}

TEST(Sweep, KilledAndResumedEqualsUninterrupted) {
  const fs::path root = tempDir("sweep");
  const fs::path whole = root / "whole", resumed = root / "resumed";
  const CliRun a = runCli(with(kGrid, {"--jobs", "2", "--out", whole.string()}));
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(finishedPoints(whole), 16);

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::vector<std::string> args = with(kGrid, {"--jobs", "2", "--out", resumed.string()});
    std::vector<char*> argv{const_cast<char*>(DUET_CLI)};
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execv(DUET_CLI, argv.data());
    _exit(127);
  }
  // Kill it once some, not all, points are done (polling the folder, no timing assumption).
  int done = 0;
  for (;;) {
    done = finishedPoints(resumed);
    int ws = 0;
    if (waitpid(pid, &ws, WNOHANG) == pid) FAIL() << "the sweep ended before it could be killed";
    if (done >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  const int at_kill = finishedPoints(resumed);
  ASSERT_LT(at_kill, 16) << "the sweep finished before the kill";
  // Every folder present is complete (atomic rename): it has its metrics.
  for (const auto& e : fs::directory_iterator(resumed))
    if (e.path().filename().string().rfind("point_", 0) == 0) {
      EXPECT_TRUE(fs::exists(e.path() / "metrics.json"));
    }

  const CliRun b = runCli(with(kGrid, {"--jobs", "2", "--out", resumed.string()}));
  ASSERT_EQ(b.code, 0) << b.err;
  // The rerun ran only the missing points (children may have finished one more after the count).
  const std::string already = " already done, ";
  const auto pos = b.out.find(already);
  ASSERT_NE(pos, std::string::npos) << b.out;
  const int skipped = std::stoi(b.out.substr(b.out.rfind(", ", pos - 1) + 2));
  EXPECT_GE(skipped, at_kill);
  EXPECT_LT(skipped, 16);
  EXPECT_NE(b.out.find(std::to_string(16 - skipped) + " run"), std::string::npos) << b.out;
  EXPECT_EQ(readText(resumed / "sweep.csv"), readText(whole / "sweep.csv"));
  for (const auto& e : fs::directory_iterator(resumed))
    EXPECT_NE(e.path().filename().string().rfind(".point_", 0), 0u) << "leftover " << e.path();

  // A third run has nothing to do and leaves sweep.csv as it was.
  const CliRun c = runCli(with(kGrid, {"--jobs", "2", "--out", resumed.string()}));
  EXPECT_NE(c.out.find("16 already done, 0 run"), std::string::npos) << c.out;
  EXPECT_EQ(readText(resumed / "sweep.csv"), readText(whole / "sweep.csv"));

  // Shards: two shards into one folder make the same table.
  const fs::path sharded = root / "sharded";
  ASSERT_EQ(runCli(with(kGrid, {"--shard", "0/2", "--out", sharded.string()})).code, 0);
  EXPECT_EQ(finishedPoints(sharded), 8);
  ASSERT_EQ(runCli(with(kGrid, {"--shard", "1/2", "--out", sharded.string()})).code, 0);
  EXPECT_EQ(readText(sharded / "sweep.csv"), readText(whole / "sweep.csv"));

  // Physics (robot alone): the cueing hand's measured displacement grows with delta_d at f_d = 0
  // (HD), and with f_d at delta_d = 0 (HW: the compliant hand yields to the virtual wrench).
  std::ifstream in(whole / "sweep.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) header.push_back(f);
  }
  const auto col = [&](const std::string& n) { return std::size_t(std::find(header.begin(), header.end(), n) - header.begin()); };
  const std::size_t f_col = col("signal.f_d"), d_col = col("signal.delta_d"), m_col = col("cue.haptic_displacement.magnitude");
  ASSERT_LT(m_col, header.size());
  std::map<std::pair<double, double>, double> disp;
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) v.push_back(f);
    disp[{std::stod(v[f_col]), std::stod(v[d_col])}] = std::stod(v[m_col]);
  }
  const double deltas[4] = {0, 0.1 / 3, 0.2 / 3, 0.1};
  for (int i = 0; i + 1 < 4; ++i) {
    EXPECT_LT(disp.lower_bound({0, deltas[i] - 1e-9})->second, disp.lower_bound({0, deltas[i + 1] - 1e-9})->second)
        << "HD: delta_d " << deltas[i];
    EXPECT_LT(disp.lower_bound({double(i), -1})->second, disp.lower_bound({double(i + 1), -1})->second)
        << "HW: f_d " << i;
  }
  fs::remove_all(root);
}

TEST(Sweep, BadInputExitsTwoWithOneLineAndNoFolder) {
  const fs::path root = tempDir("sweep_bad");
  std::ofstream(root / "file") << "x";
  const fs::path out = root / "out";
  const std::vector<std::string> base = {"--grid", "signal.torso_dq=0:0.1:2", "--set", "trial.duration_s=2", "--out", out.string()};
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {with({"--signals", "XY"}, base), "XY"},
      {with({"--signals", "HW", "--set", "signal.f_d=-1"}, with(base, {})), "signal.f_d"},
      {{"--signals", "HW", "--grid", "signal.f_d=-1:1:2", "--out", out.string()}, "signal.f_d"},
      {with({"--signals", "HW", "--set", "signal.delta_d=nan"}, base), "signal.delta_d"},
      {{"--signals", "HD", "--grid", "signal.delta_d=0:0.4:2", "--out", out.string()}, "signal.delta_d"},
      {with({"--signals", "HW", "--set", "trial.duration_s=0"}, {"--grid", "signal.f_d=0:1:2", "--out", out.string()}), "trial.duration_s"},
      {{"--signals", "HW", "--grid", "no.such_key=0:1:2", "--out", out.string()}, "no.such_key"},
      {{"--signals", "HW", "--grid", "signal.f_d=0:1:2", "--set", "trial.duration_s=2", "--out", (root / "file" / "sub").string()}, "--out"},
      {with({"--signals", "HW", "--jobs", "0"}, base), "--jobs"},
      {with({"--signals", "HW", "--shard", "2/2"}, base), "--shard"},
      {with({"--signals", "HW", "--set", "signal.torso_dq=0.05"}, base), "signal.torso_dq"},  // --set and --grid
  };
  for (const auto& c : cases) {
    const CliRun r = runCli(with({"sweep"}, c.args));
    EXPECT_EQ(r.code, 2) << c.names << ": " << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.names;
  }
  fs::remove_all(root);
}

TEST(SweepFolder, LockKeepsTwoRunsApartButLetsShardsShare) {
  duet::test::TempDir root("sweep_lock");
  const std::string dir = root.path().string();
  using Mode = FolderLock::Mode;
  {
    const FolderLock whole(dir, Mode::whole);
    // flock(2) locks belong to the open file: a second open in this process conflicts too.
    EXPECT_THROW(FolderLock(dir, Mode::whole), duet::InputError);
    EXPECT_THROW(FolderLock(dir, Mode::shard, parseShard("0/2")), duet::InputError);
    EXPECT_THROW(FolderLock(dir, Mode::shared), duet::InputError);
    // The CLI refuses with exit 2 and one line naming the folder, and writes nothing.
    const CliRun r = runCli(with(kGrid, {"--out", dir}));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("'" + dir + "' is in use"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(root.path() / "point_0000"));
  }
  {
    const FolderLock a(dir, Mode::shard, parseShard("0/2")), b(dir, Mode::shard, parseShard("1/2"));
    const FolderLock merge(dir, Mode::shared);
    EXPECT_THROW(FolderLock(dir, Mode::shard, parseShard("1/2")), duet::InputError);  // the same shard twice
    EXPECT_THROW(FolderLock(dir, Mode::whole), duet::InputError);
  }
  EXPECT_NO_THROW(FolderLock(dir, Mode::whole));  // released with its holders
}

TEST(SweepFolder, TemporariesNameTheirOwner) {
  duet::test::TempDir root("sweep_tmp");
  const std::string target = (root.path() / "point_0003").string();
  const std::string mine = fs::path(temporaryName(target)).filename().string();
  const auto owner = parseTemporaryName(mine);
  ASSERT_TRUE(owner);
  EXPECT_EQ(owner->target, "point_0003");
  EXPECT_EQ(owner->pid, long(getpid()));
  EXPECT_TRUE(temporaryOwnerAlive(*owner));
  EXPECT_FALSE(parseTemporaryName("point_0003"));
  EXPECT_FALSE(parseTemporaryName(".lock.0-of-2"));
  // A reaped child's pid names no process: its temporary is stale and removed; a live owner's
  // (this process) and another host's without a job (cannot be asked) stay.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  TemporaryOwner dead = *owner;
  dead.pid = child;
  const std::string dead_name = ".point_0004.tmp~" + dead.host + "~" + std::to_string(child) + "~";
  ASSERT_TRUE(parseTemporaryName(dead_name));
  EXPECT_FALSE(temporaryOwnerAlive(*parseTemporaryName(dead_name)));
  const std::string other = ".point_0005.tmp~no-such-host.example~1~";
  for (const auto& n : {mine, dead_name, other}) fs::create_directories(root.path() / n);
  removeStaleTemporaries(root.path().string());
  EXPECT_TRUE(fs::exists(root.path() / mine));
  EXPECT_FALSE(fs::exists(root.path() / dead_name));
  EXPECT_TRUE(fs::exists(root.path() / other));
}

TEST(SweepFolder, ConcurrentTableWritersEachReplaceItWhole) {
  // 8 processes rewrite one table 50 times each, with texts of different lengths: every read
  // sees one writer's whole text, and no temporary is left.
  duet::test::TempDir root("sweep_concurrent");
  const std::string table = (root.path() / "sweep.csv").string();
  auto text = [](int w) { return std::string(std::size_t(1000 + 997 * w), char('a' + w)) + "\n"; };
  std::vector<pid_t> writers;
  for (int w = 0; w < 8; ++w) {
    const pid_t pid = fork();
    if (pid == 0) {
      int code = 0;
      try {
        for (int k = 0; k < 50; ++k) writeSharedFile(table, text(w));
      } catch (...) {
        code = 1;
      }
      _exit(code);
    }
    writers.push_back(pid);
  }
  int torn = 0, reads = 0;
  for (int k = 0; k < 200; ++k) {
    const std::string got = readText(table);
    if (got.empty()) continue;  // not written yet
    ++reads;
    const int w = got[0] - 'a';
    torn += w < 0 || w >= 8 || got != text(w);
  }
  for (pid_t pid : writers) {
    int ws = 0;
    waitpid(pid, &ws, 0);
    EXPECT_TRUE(WIFEXITED(ws) && WEXITSTATUS(ws) == 0) << "a writer failed";
  }
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_EQ(std::distance(fs::directory_iterator(root.path()), fs::directory_iterator()), 1);
}

}  // namespace
