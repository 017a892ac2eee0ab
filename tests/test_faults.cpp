// Injected faults (docs/reliability.md): a simulation whose state goes non-finite mid-run.
// CoSimulation checks every q and u once per control period; a trial that diverges exits 1 with
// one line naming the time and the coordinate and leaves no output folder; a sweep records the
// point as failed (no point folder, named on stderr, absent from sweep.csv) and runs the rest.
// The fault is injected through the test-only DUET_TEST_FAULT_NAN_AT_S (coupling/simulation.h),
// which sets the robot's first moving joint's velocity to NaN at the first period ending at or
// after the time it holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "duet/coupling/simulation.h"
#include "duet/experiments/config.h"
#include "duet/experiments/standing.h"
#include "duet/experiments/trial.h"

#include "support/duet_test_support.h"

namespace {

namespace fs = std::filesystem;
using duet::test::CliRun;
using duet::test::readText;
using duet::test::TempDir;

/// Sets the fault hook for one scope (the CLI children inherit the environment).
class ScopedFault {
 public:
  explicit ScopedFault(const std::string& t) { setenv(duet::coupling::kFaultNanEnv, t.c_str(), 1); }
  ~ScopedFault() { unsetenv(duet::coupling::kFaultNanEnv); }
};

/// The robot's first moving, unlocked joint in file order: the one the hook poisons.
std::string firstMovingJoint() {
  const auto& model = duet::test::reemc();
  duet::coupling::CoSimulation sim(model);
  for (const auto& j : sim.robot().built().joints)
    if (!j.locked) return j.name;
  return "";
}

/// The text's last line, without its '\n'.
std::string lastLine(const std::string& text) {
  std::string t = text;
  if (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

TEST(Faults, DivergedSimulationThrowsNamingTimeAndCoordinate) {
  ScopedFault fault("0.1");
  duet::coupling::CoSimulation sim(duet::test::reemc());
  sim.placeStanding(duet::experiments::standingPosture());
  const double dt = sim.params().control_period_s;
  // The periods before 0.1 s run; the one that reaches it throws. (The count allows for the
  // time being a sum of 2 ms steps, one period either way.)
  int periods = 0;
  try {
    for (; periods < 1000; ++periods) sim.advance();
    FAIL() << "no divergence reported";
  } catch (const duet::coupling::SimulationDiverged& e) {
    EXPECT_NEAR(e.time(), 0.1, dt + 1e-12);
    EXPECT_NEAR(periods, 0.1 / dt - 1, 1.0);
    EXPECT_EQ(e.coordinate(), "robot joint '" + firstMovingJoint() + "' u");
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_NE(what.find("simulation diverged at t = 0.1"), std::string::npos) << what;
  }
}

TEST(Faults, NoHookNoCheckFires) {
  // The same run without the hook: a standing robot stays finite (the check does not fire on
  // a healthy state), and its final state has no NaN.
  unsetenv(duet::coupling::kFaultNanEnv);
  duet::coupling::CoSimulation sim(duet::test::reemc());
  sim.placeStanding(duet::experiments::standingPosture());
  for (int k = 0; k < 100; ++k) ASSERT_NO_THROW(sim.advance());
  const SimTK::Vector& u = sim.getState().getU();
  for (int i = 0; i < u.size(); ++i) EXPECT_TRUE(std::isfinite(u[i]));
}

TEST(Faults, DivergedTrialExitsOneWithOneLineAndNoFolder) {
  TempDir dir;
  const fs::path out = dir.path() / "trial";
  ScopedFault fault("2.0");
  const CliRun run = duet::test::runCli({"trial", "--signals", "HW+SC", "--duration", "2", "--out", out.string()});
  EXPECT_EQ(run.code, 1) << run.err;
  // Besides the progress lines ("trial 40%", one a tenth off a terminal), one error line, last.
  const std::string last = lastLine(run.err);
  EXPECT_EQ(run.err.find("duet: "), run.err.rfind("duet: ")) << "more than one error line: " << run.err;
  EXPECT_TRUE(std::regex_match(last, std::regex("duet: simulation diverged at t = 2(\\.00[0-9]*)? s: robot joint '" +
                                                firstMovingJoint() + "' u is not finite")))
      << run.err;
  EXPECT_FALSE(fs::exists(out)) << "a diverged trial left its output folder";
}

TEST(Faults, SweepRecordsTheDivergedPointAsFailedAndRunsTheOthers) {
  // Two points: trial.duration_s 1 s ends at 4.2 s (start and end holds 1.6 s each), 3 s at
  // 6.2 s; the fault at 5 s reaches only the second.
  TempDir dir;
  const fs::path out = dir.path() / "sweep";
  ScopedFault fault("5");
  const CliRun run = duet::test::runCli({"sweep", "--signals", "HW", "--grid", "trial.duration_s=1:3:2",
                                         "--jobs", "2", "--out", out.string()});
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("duet: point_0001: simulation diverged at t = 5"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("duet: sweep: point_0001 failed (exit 1)"), std::string::npos) << run.err;
  EXPECT_TRUE(fs::exists(out / "point_0000" / "metrics.json"));
  EXPECT_FALSE(fs::exists(out / "point_0001"));
  for (const auto& e : fs::directory_iterator(out))  // no temporary left behind
    EXPECT_NE(e.path().filename().string().rfind(".point_", 0), 0u) << e.path();
  const std::string csv = readText(out / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;  // header + point 0
  EXPECT_EQ(csv.find("\n1,"), std::string::npos) << csv;
}

}  // namespace
