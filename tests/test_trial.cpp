// The trial in the walking contact simulation, robot alone (--partner none): the
// leading signals HD, HW, TR, the safety stop, the command order, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "duet/experiments/columns.h"
#include "duet/experiments/config.h"
#include "duet/experiments/trial.h"
#include "duet/experiments/trial_events.h"
#include "duet/experiments/timeseries.h"
#include "duet/input_error.h"
#include "duet/robot/upper_body_task.h"

#include "support/duet_test_support.h"

namespace {

using namespace duet;
using experiments::EventKind;
using experiments::TrialParams;
using experiments::TrialResult;

const std::shared_ptr<const duet::robot::RobotModel>& model() { return duet::test::reemc(); }

TrialParams trial(const std::string& signals, double duration) {
  TrialParams p = experiments::defaultTrialParams();
  p.with_partner = false;  // the robot alone
  p.leading->signals = robot::SignalSet::parse(signals);
  p.duration_s = duration;
  return p;
}

/// The sample nearest to time t.
const experiments::RobotSample& at(const TrialResult& r, double t) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    if (std::abs(r.samples[i].robot.t - t) < std::abs(r.samples[best].robot.t - t)) best = i;
  return r.samples[best].robot;
}

/// Hand `side`'s position in the base frame, m.
Eigen::Vector3d hand(const experiments::RobotSample& s, int side) {
  const SimTK::Vec3& p = s.hand_B[std::size_t(side)];
  return {p[0], p[1], p[2]};
}

std::vector<double> cueOnsets(const TrialResult& r) {
  std::vector<double> t;
  for (const auto& e : r.events)
    if (e.kind == EventKind::Cue) t.push_back(e.t);
  return t;
}

/// The time of step n's first lift-off of its stepping foot (the box step starts with the left
/// foot and alternates); the other foot's touchdown bounces may carry the same step number.
double firstLiftoff(const TrialResult& r, int n) {
  const int foot = n % 2 == 1 ? 0 : 1;
  for (const auto& e : r.events)
    if (e.kind == EventKind::Liftoff && e.step == n && e.foot == foot) return e.t;
  return 1e9;
}

/// The box step's cue directions and hands, steps 1..6 (box_step.md).
const double kDir[6][2] = {{1, 0}, {1, -1}, {0, -1}, {-1, 0}, {-1, 1}, {0, 1}};
const int kHand[6] = {0, 1, 0, 1, 0, 1};

using experiments::makeEvent;

/// events.csv's row of `e` (the line after the header).
std::string eventRow(const experiments::TrialEvent& e) {
  const std::string csv = experiments::formatEventsCsv({e});
  const std::size_t nl = csv.find('\n');
  return csv.substr(nl + 1, csv.size() - nl - 2);
}

TEST(TrialFiles, EventColumnsAreTypedFromTheRecord) {
  using experiments::Actor;
  const std::string csv = experiments::formatEventsCsv({});
  EXPECT_EQ(csv,
            "t,actor,kind,step,box_step,foot,hand,confidence,channel,first_percept_t,go_t,waited_s,hesitation_s,"
            "decided_confidence,hand_error_m,text\n");
  auto lift = makeEvent(2.5, Actor::Robot, EventKind::Liftoff);
  lift.foot = 0;
  lift.step = 3;
  EXPECT_EQ(eventRow(lift), "2.5,robot,liftoff,3,,left,,,,,,,,,,");
  auto cue = makeEvent(1.6, Actor::Robot, EventKind::Cue);
  cue.step = 2;
  cue.box_step = 2;
  cue.hand = 1;
  EXPECT_EQ(eventRow(cue), "1.6,robot,cue,2,2,,right,,,,,,,,,");
  auto stop = makeEvent(4, Actor::Robot, EventKind::SafetyStop);
  stop.hand = 0;
  stop.hand_error_m = 0.1503;
  EXPECT_EQ(eventRow(stop), "4,robot,safety_stop,,,,left,,,,,,,,0.1503,");
  // A decision: waited and hesitation are its time less the first percept's and the go percept's.
  auto decision = makeEvent(1.9, Actor::Human, EventKind::Decision);
  decision.foot = 1;
  decision.box_step = 2;
  decision.confidence = 0.85714;
  decision.channel = duet::human::PerceptChannel::Displacement;
  decision.first_percept_t = 1.5;
  decision.go_t = 1.75;
  EXPECT_EQ(eventRow(decision), "1.9,human,decision,,2,right,,0.85714,displacement,1.5,1.75,0.4,0.15,,,");
  auto human_land = makeEvent(3.1, Actor::Human, EventKind::Landing);
  human_land.foot = 0;
  EXPECT_EQ(eventRow(human_land), "3.1,human,landing,,,left,,,,,,,,,,");
  auto speech = makeEvent(1.0 / 3, Actor::Robot, EventKind::Speech);
  speech.text = "One, forward";
  EXPECT_EQ(eventRow(speech), "0.333333333,robot,speech,,,,,,,,,,,,,\"One, forward\"");
  // One described column per written column.
  EXPECT_EQ(experiments::eventColumnInfo().size(),
            std::size_t(std::count(csv.begin(), csv.end(), ',') + 1));
}

TEST(TrialFiles, TimeseriesColumnsFollowTheInterface) {
  experiments::Sample s;
  s.robot.t = 0.01;
  s.robot.hand_B[1] = SimTK::Vec3(0.1, 0.2, 1.0 / 3);
  const std::string alone = experiments::formatTimeseriesCsv({s}, false);
  const std::string header = alone.substr(0, alone.find('\n'));
  EXPECT_EQ(header.rfind("t,left_hand_x,left_hand_y,left_hand_z,right_hand_x,right_hand_y,right_hand_z,"
                         "left_ft_fx,left_ft_fy,left_ft_fz,right_ft_fx,right_ft_fy,right_ft_fz,torso_yaw,"
                         "torso_pitch,robot_com_x,robot_com_y,zmp_x,zmp_y,", 0), 0u) << header;
  EXPECT_NE(alone.find("\n0.01,0,0,0,0.1,0.2,0.333333333,"), std::string::npos) << alone;
  s.follower = experiments::FollowerSample{};
  const std::string with = experiments::formatTimeseriesCsv({s}, true);
  EXPECT_NE(with.find(",human_com_x,human_com_y,"), std::string::npos);
  EXPECT_EQ(experiments::calcRow(s).size(), std::size_t(std::count(with.begin(), with.begin() + long(with.find('\n')), ',') + 1));
}

TEST(Trial, HandDisplacementMovesTheSteppingSidesHand) {
  const TrialResult r = experiments::runTrial(model(), trial("HD", 9));
  ASSERT_FALSE(r.fell);
  const auto& rest = at(r, 1.5);
  const auto onsets = cueOnsets(r);
  ASSERT_GE(onsets.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto& row = at(r, onsets[k] + 0.9);  // cue settled, during the step
    const int h = kHand[k];
    const Eigen::Vector3d d = hand(row, h) - hand(rest, h);
    const Eigen::Vector3d want(0.05 * kDir[k][0], 0.05 * kDir[k][1], 0);
    // 5 cm along each non-zero component (box_step.md), within 5 mm.
    EXPECT_LT((d - want).norm(), 5e-3) << "step " << k + 1 << " moved " << d.transpose();
    EXPECT_LT((hand(row, 1 - h) - hand(rest, 1 - h)).norm(), 5e-3) << "step " << k + 1;
  }
}

TEST(Trial, TorsoRotationTurnsTheTorsoAndKeepsTheHands) {
  const TrialResult r = experiments::runTrial(model(), trial("TR", 9));
  ASSERT_FALSE(r.fell);
  const auto& rest = at(r, 1.5);
  const auto onsets = cueOnsets(r);
  const double yaw[6] = {-0.1, 0.1, 0.0, -0.1, 0.1, 0.0};  // box_step.md TR signs
  for (int k = 0; k < 6; ++k) {
    const auto& row = at(r, onsets[k] + 0.9);
    EXPECT_NEAR(row.torso_yaw, yaw[k], 0.01) << "step " << k + 1;
    EXPECT_NEAR(row.torso_pitch, rest.torso_pitch, 0.01);
    for (int h = 0; h < 2; ++h)
      EXPECT_LT((hand(row, h) - hand(rest, h)).norm(), 0.01) << "step " << k + 1;
  }
}

TEST(Trial, HandWrenchYieldsLinearlyWithTheForce) {
  std::array<Eigen::Vector3d, 2> moved;
  const double f_d[2] = {1.5, 0.75};
  for (int i = 0; i < 2; ++i) {
    TrialParams p = trial("HW", 2);
    p.leading->f_d_N = f_d[i];
    const TrialResult r = experiments::runTrial(model(), p);
    const auto onsets = cueOnsets(r);
    moved[i] = hand(at(r, onsets[0] + 0.9), 0) - hand(at(r, 1.5), 0);
  }
  // Step 1 cues forward with the left hand: it yields forward, and half the force gives half
  // the motion (5%: the laws are linear below eps_F, only the walking disturbs the hand).
  EXPECT_GT(moved[0].x(), 2e-3) << moved[0].transpose();
  EXPECT_GT(moved[0].x(), 0.57 * moved[0].norm());
  EXPECT_NEAR(moved[1].norm() / moved[0].norm(), 0.5, 0.025);
}

TEST(Trial, ComplianceToAPushWhileWalking) {
  // 10 N forward on the left palm (above eps_F) for 0.8 s during the box step: the hand yields
  // along the push, the impedance ramps to 0 over t_t, and 2 s after release it is back.
  TrialParams p = trial("NS", 8);
  p.forces.push_back({robot::ReemcNames::hand[0], SimTK::Vec3(0), SimTK::Vec3(10, 0, 0), 3.0, 3.8});
  const TrialResult r = experiments::runTrial(model(), p);
  ASSERT_FALSE(r.fell);
  EXPECT_FALSE(r.safety_stop);
  const TrialResult quiet = experiments::runTrial(model(), trial("NS", 8));
  const Eigen::Vector3d d_push = hand(at(r, 3.8), 0) - hand(at(quiet, 3.8), 0);
  EXPECT_GT(d_push.x(), 0.01) << d_push.transpose();
  EXPECT_GT(d_push.x(), 0.57 * d_push.norm()) << d_push.transpose();  // J J^T anisotropy
  const Eigen::Vector3d d_back = hand(at(r, 5.8), 0) - hand(at(quiet, 5.8), 0);
  EXPECT_LT(d_back.norm(), 5e-3) << d_back.transpose();
}

TEST(Trial, SafetyStopWhenAHandIsPulledAway) {
  TrialParams p = trial("NS", 10);
  // The partner pulls the left hand away: 60 N backward from t = 3 s.
  p.forces.push_back({robot::ReemcNames::hand[0], SimTK::Vec3(0), SimTK::Vec3(-60, 0, 0), 3.0, 1e9});
  const TrialResult r = experiments::runTrial(model(), p);
  ASSERT_TRUE(r.safety_stop);
  EXPECT_FALSE(r.fell);
  // The stop fires within one control tick of the error crossing 0.15 m: the hand moves at
  // most ~1.5 m/s (the arm joints' 1.5 rad/s limit on a chain under 1 m), so by at most
  // 1.5 m/s x the control period past the threshold.
  EXPECT_GT(r.safety_stop_hand_error_m, 0.15);
  EXPECT_LT(r.safety_stop_hand_error_m, 0.15 + 1.5 * p.sim.control_period_s);
  // No new step starts: no lift-off of a later planned step than the one in progress. (Under
  // the sustained 60 N drag the standing robot's soles may unload and reload: those lift-offs
  // belong to no planned step, step 0.)
  int last_step_before = 0, later_steps = 0;
  for (const auto& e : r.events) {
    if (e.kind != EventKind::Liftoff || e.actor != experiments::Actor::Robot) continue;
    if (e.t <= *r.safety_stop_time_s) last_step_before = std::max(last_step_before, e.step);
    else later_steps += e.step > last_step_before;
  }
  EXPECT_EQ(later_steps, 0);
  EXPECT_LE(r.robot_steps, int(*r.safety_stop_time_s - 1.6) + 1);
  // The robot ends standing: both feet loaded at the end.
  const auto& last = r.samples.back().robot;
  EXPECT_GT(last.sole_fz[0], 100);
  EXPECT_GT(last.sole_fz[1], 100);
}

TEST(Trial, SequentialOrderDelaysLiftOffByCueAndSpeech) {
  const TrialResult r = experiments::runTrial(model(), trial("HW+SC", 6));
  const robot::LeadingParams lp;
  // Measured: each cue onset to the next lift-off event.
  std::vector<double> onsets = cueOnsets(r);
  ASSERT_GE(onsets.size(), 2u);
  const char* words[2] = {"One", "Two"};
  for (int k = 0; k < 2; ++k) {
    const double expected = lp.cue_motion_s + robot::calcSpeechDuration(words[k], lp.speech);
    // Detection: the sole's force falls under 5 N 28-32 ms after the planned lift-off
    // (measured at 1 and 2 ms steps), so the measured delay is the law's plus up to 40 ms.
    EXPECT_NEAR(firstLiftoff(r, k + 1) - onsets[k], expected + 0.02, 0.02) << "step " << k + 1;
  }
}

TEST(Trial, ConcurrentCueLeadsLiftOffByLeadTime) {
  TrialParams p = trial("HD+SD", 4);
  p.leading->mode = robot::TimingMode::Concurrent;
  const TrialResult r = experiments::runTrial(model(), p);
  const auto onsets = cueOnsets(r);
  ASSERT_GE(onsets.size(), 3u);
  // Lift-off detection: up to 40 ms late as above, or up to 40 ms early after the previous
  // step's touchdown bounce (measured: 0.268-0.33 s at 2 ms steps, 0.29-0.33 s at 1 ms).
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_NEAR(firstLiftoff(r, int(k) + 1) - onsets[k], p.leading->lead_s, 0.04) << "step " << k + 1;
  // Steps keep the step rate.
  EXPECT_EQ(r.robot_steps, 4);
}

TEST(Trial, BadInputExitsTwoNamingTheKey) {
  const std::string out = ::testing::TempDir() + "duet_trial_bad";
  auto run = [&](const std::string& args, std::string& err) {
    const std::string cmd = std::string(DUET_CLI) + " trial --out " + out + " " + args +
                            " > /dev/null 2> " + out + ".err";
    const int status = std::system(cmd.c_str());
    std::ifstream in(out + ".err");
    std::getline(in, err);
    return WEXITSTATUS(status);
  };
  std::string err;
  EXPECT_EQ(run("--signals HW+XY", err), 2);
  EXPECT_NE(err.find("--signals"), std::string::npos) << err;
  EXPECT_EQ(run("--signals HW --set signal.f_d=-1", err), 2);
  EXPECT_NE(err.find("signal.f_d"), std::string::npos) << err;
  EXPECT_EQ(run("--signals HD --set signal.delta_d=0.31", err), 2);
  EXPECT_NE(err.find("signal.delta_d"), std::string::npos) << err;
  EXPECT_EQ(run("--signals TR --set signal.torso_dq=nan", err), 2);
  EXPECT_NE(err.find("signal.torso_dq"), std::string::npos) << err;
  EXPECT_EQ(run("--signals NS --set no.such_key=1", err), 2);
  EXPECT_NE(err.find("no.such_key"), std::string::npos) << err;
  // An --out that cannot be created is refused before the trial runs (it used to run 30 s,
  // then fail with exit 1): /proc takes no new directories, even from root.
  const std::string cmd = std::string(DUET_CLI) + " trial --signals HW --out /proc/duet_nope/x > /dev/null 2> " + out + ".err";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  std::ifstream in(out + ".err");
  std::getline(in, err);
  EXPECT_NE(err.find("--out"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(out + "/summary.json").good());
}

}  // namespace
