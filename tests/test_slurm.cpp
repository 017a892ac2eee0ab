// duet on a real Slurm (scripts/local-slurm.sh start): a sweep and a protocol through --slurm
// write the same tables as local runs, a cancelled array task is made up by the same command
// again, the generated script passes sbatch --test-only, and --slurm without sbatch is exit 2.
// Each test that needs Slurm FAILS (not skips) with the reason when Slurm is not up.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "support/duet_test_support.h"

namespace {

namespace fs = std::filesystem;
using duet::test::CliRun;
using duet::test::readText;
using duet::test::runCli;
using duet::test::with;
using duet::test::shellQuote;

/// A shell command's exit status and stdout.
struct Shell {
  int code = -1;
  std::string out;
};

Shell shell(const std::string& command) {
  duet::test::TempDir tmp("slurm_sh");
  const fs::path out = tmp.path() / "out";
  const int rc = std::system((command + " > " + shellQuote(out.string()) + " 2>&1").c_str());
  return {rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readText(out)};
}

/// Why Slurm cannot take jobs here ("" when it can): sinfo must answer and show a node that
/// takes work.
std::string slurmProblem() {
  // A node still "completing" the previous test's cancelled jobs takes work again within
  // seconds: wait up to 60 s for it before calling Slurm unusable.
  std::string states;
  for (int tries = 0; tries < 60; ++tries) {
    const Shell s = shell("sinfo -h -o %T");
    if (s.code != 0)
      return "Slurm is not up (sinfo: exit " + std::to_string(s.code) + ": " + s.out +
             "); start it with scripts/local-slurm.sh start";
    if (s.out.find("idle") != std::string::npos || s.out.find("mix") != std::string::npos ||
        s.out.find("alloc") != std::string::npos)
      return "";
    states = s.out;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  return "Slurm has no node that takes work after 60 s (sinfo states: " + states + ")";
}

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string problem = slurmProblem();
    if (!problem.empty()) FAIL() << problem;
  }
};

/// The job ids of "slurm: array job A (...), merge job M after it".
std::pair<std::string, std::string> jobIds(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(array job (\d+) .*merge job (\d+))"))) return {};
  return {m[1], m[2]};
}

/// Waits until none of `jobs` is queued or running (squeue lists it no more). A bound of 10 min
/// (the ctest TIMEOUT) keeps a stuck queue from hanging; the jobs themselves take seconds.
void waitForJobs(const std::vector<std::string>& jobs) {
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const Shell s = shell("squeue -h -j " + list + " -o '%i %T' | grep -v -E 'COMPLETED|CANCELLED|FAILED|TIMEOUT'");
    if (s.out.empty()) return;
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(10)) << "jobs still queued: " << s.out;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// 3 x 3 points, 3 s trials, the robot alone: seconds per point.
const std::vector<std::string> kSweep = {"sweep", "--signals", "HW+HD", "--grid", "signal.f_d=0:2:3", "--grid",
                                         "signal.delta_d=0:0.1:3", "--set", "trial.duration_s=3",
                                         "--set", "trial.partner=none"};

TEST_F(Slurm, SweepEqualsTheLocalSweep) {
  duet::test::TempDir root("slurm_sweep");
  const fs::path local = root.path() / "local", cluster = root.path() / "cluster";
  const CliRun a = runCli(with(kSweep, {"--jobs", "2", "--out", local.string()}));
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun b = runCli(with(kSweep, {"--slurm", "--tasks", "2", "--out", cluster.string()}));
  ASSERT_EQ(b.code, 0) << b.err;
  const auto [array, merge] = jobIds(b.out);
  ASSERT_FALSE(merge.empty()) << b.out;
  // The generated array script is one that sbatch accepts as written.
  const Shell test_only = shell("sbatch --test-only " + shellQuote((cluster / "slurm" / "array.sbatch").string()));
  EXPECT_EQ(test_only.code, 0) << test_only.out;
  EXPECT_NE(readText(cluster / "slurm" / "merge.sbatch").find("--dependency=afterany:" + array), std::string::npos);
  waitForJobs({array, merge});
  EXPECT_EQ(readText(cluster / "sweep.csv"), readText(local / "sweep.csv"));
  const CliRun st = runCli({"status", cluster.string()});
  EXPECT_EQ(st.out.substr(0, st.out.find('\n')), "sweep " + cluster.string() + ": 9 points, 9 finished, 0 running, 0 missing");
  // Nothing missing: the same command submits nothing.
  const CliRun again = runCli(with(kSweep, {"--slurm", "--tasks", "2", "--out", cluster.string()}));
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;
  EXPECT_EQ(readText(cluster / "sweep.csv"), readText(local / "sweep.csv"));
}

TEST_F(Slurm, CancelledTaskIsMadeUpByTheSameCommand) {
  duet::test::TempDir root("slurm_cancel");
  const fs::path local = root.path() / "local", cluster = root.path() / "cluster";
  ASSERT_EQ(runCli(with(kSweep, {"--jobs", "2", "--out", local.string()})).code, 0);
  const auto command = with(kSweep, {"--slurm", "--tasks", "3", "--out", cluster.string()});
  const CliRun b = runCli(command);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto [array, merge] = jobIds(b.out);
  ASSERT_FALSE(merge.empty()) << b.out;
  // Cancel the first task seen running (3 points of seconds each: it is mid-run).
  std::string cancelled;
  const auto start = std::chrono::steady_clock::now();
  while (cancelled.empty()) {
    const Shell s = shell("squeue -h -r -j " + array + " -t RUNNING -o %i");
    std::stringstream ss(s.out);
    if (std::string id; ss >> id) {
      ASSERT_EQ(shell("scancel " + id).code, 0);
      cancelled = id;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(5)) << "no task ever ran";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  waitForJobs({array, merge});
  const CliRun mid = runCli({"status", cluster.string()});
  std::smatch m;
  ASSERT_TRUE(std::regex_search(mid.out, m, std::regex(R"((\d+) missing)"))) << mid.out;
  ASSERT_GT(std::stoi(m[1]), 0) << "task " << cancelled << " finished before it was cancelled: " << mid.out;
  EXPECT_NE(readText(cluster / "sweep.csv"), readText(local / "sweep.csv"));
  // The same command again submits only the cancelled task's shard.
  const CliRun c = runCli(command);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("(1 of 3 tasks"), std::string::npos) << c.out;
  const auto [array2, merge2] = jobIds(c.out);
  ASSERT_FALSE(merge2.empty()) << c.out;
  waitForJobs({array2, merge2});
  EXPECT_EQ(readText(cluster / "sweep.csv"), readText(local / "sweep.csv"));
  for (const auto& e : fs::directory_iterator(cluster))
    EXPECT_EQ(e.path().filename().string().find(".tmp~"), std::string::npos) << "leftover " << e.path();
}

/// The Slurm state of array task `task` ("A_2"): PENDING, RUNNING, ... or "" once it has left
/// the queue.
std::string taskState(const std::string& task) {
  const Shell s = shell("squeue -h -r -j " + task.substr(0, task.find('_')) + " -o '%i %T'");
  std::stringstream ss(s.out);
  for (std::string id, state; ss >> id >> state;)
    if (id == task) return state;
  return "";
}

TEST_F(Slurm, ResubmittingWhileTheArrayIsActiveSendsOnlyWhatNoActiveTaskHolds) {
  duet::test::TempDir root("slurm_active");
  const fs::path local = root.path() / "local", cluster = root.path() / "cluster";
  ASSERT_EQ(runCli(with(kSweep, {"--jobs", "2", "--out", local.string()})).code, 0);
  // A throttle of 1 keeps tasks 1 and 2 queued while task 0 runs (3 points of seconds each).
  const auto command = with(kSweep, {"--slurm", "--tasks", "3", "--array-throttle", "1", "--out", cluster.string()});
  const CliRun b = runCli(command);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto [array, merge] = jobIds(b.out);
  ASSERT_FALSE(merge.empty()) << b.out;

  // Every missing point is in a task still queued or running: nothing is sent twice.
  const CliRun again = runCli(command);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("nothing to submit: the missing points are all in array job " + array), std::string::npos)
      << again.out;

  // Take the last task out of the queue before it starts: the same command sends that shard
  // alone, and its merge waits for the first array too.
  const std::string last = array + "_2";
  const std::string state = taskState(last);
  ASSERT_EQ(state, "PENDING") << "task " << last << " left the queue before the test could cancel it";
  ASSERT_EQ(shell("scancel " + last).code, 0);
  for (int tries = 0; tries < 100 && !taskState(last).empty(); ++tries)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const CliRun c = runCli(command);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("(1 of 3 tasks"), std::string::npos) << c.out;
  const auto [array2, merge2] = jobIds(c.out);
  ASSERT_FALSE(merge2.empty()) << c.out;
  const std::string merge_script = readText(cluster / "slurm" / "merge.sbatch");
  EXPECT_NE(merge_script.find(array), std::string::npos) << merge_script;
  EXPECT_NE(merge_script.find(array2), std::string::npos) << merge_script;

  waitForJobs({array, array2, merge, merge2});
  EXPECT_EQ(readText(cluster / "sweep.csv"), readText(local / "sweep.csv"));
  // Two arrays and two merges recorded; the first merge was superseded, not run twice.
  const std::string jobs = readText(cluster / "slurm" / "jobs.tsv");
  EXPECT_EQ(jobs, "array " + array + " 3\nmerge " + merge + "\narray " + array2 + " 3\nmerge " + merge2 + "\n");
}

TEST_F(Slurm, ProtocolEqualsTheLocalProtocol) {
  duet::test::TempDir root("slurm_protocol");
  const fs::path local = root.path() / "local", cluster = root.path() / "cluster";
  const std::vector<std::string> protocol = {"protocol", "--participants", "2", "--seed", "3",
                                             "--set", "trial.duration_s=3", "--no-report"};
  const CliRun a = runCli(with(protocol, {"--jobs", "2", "--out", local.string()}));
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun b = runCli(with(protocol, {"--slurm", "--tasks", "2", "--out", cluster.string()}));
  ASSERT_EQ(b.code, 0) << b.err;
  const auto [array, merge] = jobIds(b.out);
  ASSERT_FALSE(merge.empty()) << b.out;
  waitForJobs({array, merge});
  for (const char* f : {"trials.csv", "signals.csv", "participants.csv", "protocol.json"}) {
    ASSERT_TRUE(fs::exists(cluster / f)) << f << "; merge log: " << shell("cat " + shellQuote((cluster / "slurm" / "logs").string()) + "/*").out;
    EXPECT_EQ(readText(cluster / f), readText(local / f)) << f;
  }
}

TEST(SlurmClient, WithoutSbatchOnPathIsExitTwoWithOneLine) {
  duet::test::TempDir root("slurm_nosbatch");
  const fs::path out = root.path() / "out";
  std::string cmd = "/usr/bin/env PATH=" + shellQuote((root.path() / "empty").string()) + " " + shellQuote(DUET_CLI);
  for (const auto& a : with(kSweep, {"--slurm", "--out", out.string()})) cmd += " " + shellQuote(a);
  const fs::path err = root.path() / "err";
  const int rc = std::system((cmd + " > /dev/null 2> " + shellQuote(err.string())).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string text = readText(err);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find("--slurm"), std::string::npos) << text;
  EXPECT_NE(text.find("sbatch"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
