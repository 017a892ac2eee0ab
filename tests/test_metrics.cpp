// Metrics on analytic signals (minimum-jerk movement, force pulses) and on hand-built trials
// whose comfort terms and confidence have closed forms; no simulation (test_metrics_sim has the
// coupled trials).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "duet/experiments/config.h"
#include "duet/experiments/metrics.h"
#include "duet/robot/leading.h"

namespace {

using namespace duet::experiments;

/// Minimum-jerk rest-to-rest movement of amplitude A over T (Flash & Hogan 1985), sampled at dt,
/// with `hold` s of rest before and after.
std::vector<std::array<double, 3>> minimumJerk(double A, double T, double dt, double hold = 0) {
  std::vector<std::array<double, 3>> path;
  for (double t = -hold; t <= T + hold + 1e-12; t += dt) {
    const double s = std::clamp(t / T, 0.0, 1.0);
    const double x = A * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    path.push_back({x, 0.5 * x, 0.0});
  }
  return path;
}

TEST(Metrics, MinimumJerkLdljMatchesTheClosedForm) {
  // -ln(T^3/v_peak^2 * 720 A^2/T^5) with v_peak = 1.875 A/T: -ln(204.8), independent of A and T.
  EXPECT_NEAR(minimumJerkLdlj(), -std::log(204.8), 1e-12);
  for (double T : {0.5, 1.0, 2.0}) {
    const auto v = logDimensionlessJerk(minimumJerk(0.13, T, 0.001), 0.001);
    ASSERT_TRUE(v);
    // Central differences: the error falls as (dt/T)^2 (measured 1.6% of DLJ at dt/T = 1/500);
    // 2.5% of DLJ is 0.025 in LDLJ.
    EXPECT_NEAR(*v, minimumJerkLdlj(), 0.025) << "T " << T;
  }
  // At the trials' 100 Hz over a 0.6 s swing (dt/T = 1/60) it is 13% of DLJ (measured): the
  // step windows are comparable with each other, not with the closed form, to better than that.
  const auto coarse = logDimensionlessJerk(minimumJerk(0.13, 0.6, 0.01), 0.01);
  ASSERT_TRUE(coarse);
  EXPECT_NEAR(*coarse, minimumJerkLdlj(), 0.2);
  EXPECT_GT(*coarse, minimumJerkLdlj());  // differences underestimate the jerk of a smooth path
}

TEST(Metrics, LdljPenalisesASuperimposedTremor) {
  auto path = minimumJerk(0.13, 1.0, 0.001);
  for (std::size_t i = 0; i < path.size(); ++i) path[i][2] += 0.002 * std::sin(2 * M_PI * 8 * 0.001 * double(i));
  const auto v = logDimensionlessJerk(path, 0.001);
  ASSERT_TRUE(v);
  // An 8 Hz, 2 mm tremor adds (2 pi 8)^6 * 0.002^2 / 2 to the jerk integral: DLJ grows by a
  // factor ~ 1 + 1.2e3, far more than the 1% discretisation error.
  EXPECT_LT(*v, minimumJerkLdlj() - 3);
  EXPECT_FALSE(logDimensionlessJerk(std::vector<std::array<double, 3>>(50, {1, 2, 3}), 0.01));
}

TEST(Metrics, ZeroPhaseLowPassKeepsSlowSignalsAndRemovesFastOnes) {
  const double rate = 100;
  std::vector<double> slow, fast;
  for (int i = 0; i < 1000; ++i) {
    slow.push_back(std::sin(2 * M_PI * 1.0 * i / rate));
    fast.push_back(std::sin(2 * M_PI * 40.0 * i / rate));
  }
  const auto s = lowPassZeroPhase(slow, rate, 10), f = lowPassZeroPhase(fast, rate, 10);
  // Forward-backward Butterworth: gain 1/(1 + (f/fc)^4), no lag: 0.9999 at 1 Hz, < 0.005 at
  // 40 Hz (prewarped, higher still).
  for (int i = 200; i < 800; ++i) {
    EXPECT_NEAR(s[std::size_t(i)], slow[std::size_t(i)], 2e-3);
    EXPECT_LT(std::abs(f[std::size_t(i)]), 0.01);
  }
}

TEST(Metrics, SustainedForceIsTheLargestForceHeldHalfASecond) {
  // 1 s at 50 N with a 0.1 s spike of 200 N inside: quasi-static 50 N, the spike is transient.
  const double dt = 0.01;
  std::vector<double> f(300, 0.0);
  for (int i = 100; i < 200; ++i) f[std::size_t(i)] = 50;
  for (int i = 140; i < 150; ++i) f[std::size_t(i)] = 200;
  EXPECT_DOUBLE_EQ(sustainedForce(f, dt, 0.5), 50);
  EXPECT_DOUBLE_EQ(sustainedForce(f, dt, 0.05), 200);
  EXPECT_DOUBLE_EQ(sustainedForce(std::vector<double>(10, 5.0), dt, 0.5), 0);  // shorter than the window
}

TEST(Metrics, DerivativeOfACubicIsExact) {
  std::vector<double> x;
  const double dt = 0.01;
  for (int i = 0; i < 100; ++i) x.push_back(std::pow(i * dt, 3));
  const auto j = derivative(x, dt, 3);
  for (int i = 5; i < 95; ++i) EXPECT_NEAR(j[std::size_t(i)], 6.0, 1e-6);
}

// ---- the effort model's constant and the reaction time ----------------------------------------

TEST(Metrics, TorqueRateCostFollowsFromVanDerZeeAndKuo) {
  // 22 N m cyclic torque: 10.5 W at 0.5 Hz, 46.8 W at 2.5 Hz (van der Zee & Kuo 2021). With
  // mean|tau| = 2A/pi = 14.0 N m and mean|dtau/dt| = 4Af = 44 and 220 N m/s: b = 36.3 / 176 =
  // 0.206, a = (10.5 - 9.08) / 14.0 = 0.102, b/a = 2.03 s; the constant rounds it to 2.0 s.
  const double c = calcTorqueRateCost(22, 0.5, 10.5, 2.5, 46.8);
  EXPECT_NEAR(c, 2.026, 0.005);
  EXPECT_NEAR(kTorqueRateCost_s, c, 0.05);  // the rounding: under 2 digits of the data's 3
  EXPECT_NEAR(calcChoiceReactionTime(6), 0.2 + 0.15 * std::log2(7.0), 1e-15);
  EXPECT_NEAR(calcChoiceReactionTime(6), 0.621, 1e-3);
}

// ---- a hand-built trial ----------------------------------------------------------------------

constexpr double kRate = 100, kDt = 1 / kRate, kEnd = 6.0;
// Three robot steps (left, right, left): lift-off 2.005, 3.005, 4.005 s (between samples, so
// that no sample sits on a window's edge), landing 0.6 s later; the first cycle starts as long
// before its lift-off as the second (0.4 s): the hold is [1.0, 1.605) s (from attend_after_s),
// the stepping time [1.605, 4.605] s.
constexpr double kLift[3] = {2.005, 3.005, 4.005}, kSwing = 0.6, kHoldEnd = 1.605, kSteppingEnd = 4.605;
constexpr double kPelvisZ = 0.9;  ///< the follower's pelvis height, m (sets omega of the balance term)

/// A trial with the follower whose every signal is given by the functions (time -> value).
struct HandBuilt {
  TrialResult r;
  TrialParams p;
  RobotFrames frames;
  std::function<double(double)> force = [](double) { return 10.0; };      ///< |f| on each follower hand, N
  std::function<double(double)> hand_x = [](double) { return 0.0; };      ///< follower hands' x, m
  std::function<double(double)> effort = [](double) { return 2.0; };      ///< arm_effort_Nm
  std::function<double(double)> dcm_error = [](double) { return 0.0; };   ///< |dcm - dcm_ref|, m
  std::function<double(double)> robot_hand_y = [](double) { return 0.0; };
  std::function<double(double)> com_x = [](double) { return 0.0; };      ///< follower COM's x, m
  /// Posteriors of the step taken: at the decision (Commit's decided_posterior; NaN: only the
  /// Decision's own 0.5), at the commit, and reviewed.
  double decided = 0.6, review = 0.9, commit = 0.8, hesitation = 0.1;
  double wait = 0;  ///< first percept -> the percept that let it start (go_t), s
  bool reviews = true, missed_last = false;

  void build() {
    r = TrialResult{};
    frames = RobotFrames{};
    r.follower.present = true;
    const SimTK::Rotation kBaseAxes(0.0, SimTK::ZAxis);  // the base along the world's axes
    for (int i = 0; i <= int(std::lround(kEnd * kRate)); ++i) {
      const double t = i * kDt;
      Sample s;
      s.robot.t = t;
      s.robot.hand_B = {SimTK::Vec3(0.3, 0.2 + robot_hand_y(t), 0), SimTK::Vec3(0.3, -0.2, 0)};
      FollowerSample f;
      for (std::size_t h = 0; h < 2; ++h) {
        f.hand_force_G[h] = SimTK::Vec3(force(t), 0, 0);
        f.hand_G[h] = SimTK::Vec3(hand_x(t), h ? -0.2 : 0.2, 1.0);
      }
      f.arm_effort_Nm = effort(t);
      f.com = SimTK::Vec2(com_x(t), 0);
      f.pelvis_z = kPelvisZ;
      f.dcm = SimTK::Vec2(dcm_error(t), 0);
      f.dcm_ref = SimTK::Vec2(0, 0);
      s.follower = f;
      r.samples.push_back(s);
      frames.t.push_back(t);
      // The stepping foot's sole travels 0.2 m forward during each swing.
      std::array<SimTK::Vec3, 2> sole{SimTK::Vec3(0, 0.075, 0), SimTK::Vec3(0, -0.075, 0)};
      for (int k = 0; k < 3; ++k) {
        // (from the first sample after the lift-off to the last before the landing)
        const double done = std::clamp((t - kLift[k] - 0.005) / (kSwing - 0.01), 0.0, 1.0);
        sole[std::size_t(k % 2)][0] += 0.2 * done;
      }
      frames.sole_W.push_back(sole);
      frames.hand_W.push_back({SimTK::Vec3(0.3, 0.2, 1), SimTK::Vec3(0.3, -0.2, 1)});
      frames.R_WB.push_back(kBaseAxes);
    }
    auto event = [&](double t, Actor a, EventKind k, int step, int foot) {
      TrialEvent e = makeEvent(t, a, k);
      e.step = step, e.foot = foot;
      return e;
    };
    for (int k = 0; k < 3; ++k) {
      const int foot = k % 2;
      r.events.push_back(event(kLift[k], Actor::Robot, EventKind::Liftoff, k + 1, foot));
      r.events.push_back(event(kLift[k] + kSwing, Actor::Robot, EventKind::Landing, 0, foot));
      if (missed_last && k == 2) continue;
      // The follower decides 0.2 s after the robot's lift-off, with the other foot.
      const double td = kLift[k] + 0.2;
      TrialEvent d = event(td, Actor::Human, EventKind::Decision, 0, 1 - foot);
      d.box_step = k + 1, d.confidence = 0.5, d.first_percept_t = td - hesitation - wait;
      d.go_t = td - hesitation;
      TrialEvent c = event(td + 0.05, Actor::Human, EventKind::Commit, 0, 1 - foot);
      c.box_step = k + 1, c.confidence = commit, c.decided_posterior = decided;
      r.events.push_back(d);
      r.events.push_back(c);
      r.events.push_back(event(td + 0.1, Actor::Human, EventKind::Liftoff, 0, 1 - foot));
      r.events.push_back(event(td + 0.1 + kSwing, Actor::Human, EventKind::Landing, 0, 1 - foot));
      if (reviews) {
        TrialEvent v = event(td + 1.0, Actor::Human, EventKind::Review, 0, 1 - foot);
        v.box_step = k + 1, v.confidence = review;
        r.events.push_back(v);
      }
      r.follower.lags_s.push_back(0.3);
      r.follower.correct.push_back(1);
    }
    if (missed_last) r.follower.lags_s.push_back(std::nan("")), r.follower.correct.push_back(0);
    std::stable_sort(r.events.begin(), r.events.end(), [](const TrialEvent& a, const TrialEvent& b) { return a.t < b.t; });
    r.robot_steps = 3;
    r.duration_s = kEnd;
  }
  TrialMetrics metrics() {
    build();
    return computeMetrics(r, p, frames);
  }
};

bool inStepping(double t) { return t >= kHoldEnd && t <= kSteppingEnd; }

TEST(Metrics, RelabellingTheSignalsChangesOnlyTheLabel) {
  HandBuilt b;
  b.robot_hand_y = [](double t) { return t > 1.7 && t < 2.0 ? 0.05 * (t - 1.7) / 0.3 : 0.0; };
  b.force = [](double t) { return 10 + (inStepping(t) ? 3 * std::sin(5 * t) : 0); };
  b.build();
  b.p.leading = duet::robot::LeadingParams{};
  nlohmann::json first;
  for (const char* name : {"HW+SC", "NS", "SD", "TR"}) {
    b.r.signals = name;
    b.p.leading->signals = duet::robot::SignalSet::parse(name);
    nlohmann::json j = toJson(computeMetrics(b.r, b.p, b.frames));
    EXPECT_EQ(j.at("signals"), name);
    j.erase("signals");
    if (first.is_null()) first = j;
    EXPECT_EQ(j, first) << name;
  }
  EXPECT_TRUE(first.at("comfort_proxy").is_number());
  EXPECT_TRUE(first.at("confidence_proxy").is_number());
}

TEST(Metrics, ForceTermIsTheExcessOverTheFollowersOwnHold) {
  // Hold 10 N, stepping 15 N: x = RMS((15 - 10) / 10) = 0.5 per hand, value 1/1.5.
  HandBuilt b;
  b.force = [](double t) { return inStepping(t) ? 15.0 : 10.0; };
  const TrialMetrics m = b.metrics();
  ASSERT_TRUE(m.comfort_terms);
  const ComfortTerms& c = *m.comfort_terms;
  EXPECT_DOUBLE_EQ(c.hold_force_N[0], 10.0);
  EXPECT_NEAR(*c.force.x, 0.5, 1e-12);
  EXPECT_NEAR(*c.force.value(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(c.stepping_rms_force_N[1], 15.0, 1e-12);
  // Below the hold costs nothing: 5 N during the stepping gives x = 0.
  b.force = [](double t) { return inStepping(t) ? 5.0 : 10.0; };
  EXPECT_DOUBLE_EQ(*b.metrics().comfort_terms->force.x, 0.0);
}

TEST(Metrics, EffortTermCountsTorqueAndItsRate) {
  // Hold: 2 N m, still: E_hold = 2. Stepping: 2 + A(1 - cos(2 pi f (t - t_hold))) over 3 s, f = 1 Hz
  // (3 periods): mean|tau| = 2 + A, mean|dtau/dt| = 4 A f, E = 2 + A + 2.0 * 4 A f.
  const double A = 0.5, f = 1.0;
  HandBuilt b;
  b.effort = [&](double t) { return inStepping(t) ? 2 + A * (1 - std::cos(2 * M_PI * f * (t - kHoldEnd))) : 2.0; };
  const ComfortTerms c = *b.metrics().comfort_terms;
  const double e_step = 2 + A + kTorqueRateCost_s * 4 * A * f;
  // The zero-phase low-pass spreads the stepping's onset over ~1/fc = 0.1 s into the hold's last
  // samples (0.6 s of hold): its rate there adds 0.3% (measured); 0.5% of 2 N m.
  EXPECT_NEAR(*c.effort_hold_Nm, 2.0, 0.01);
  // 301 samples of 3 periods plus the 10 Hz low-pass (gain 0.9999 at 1 Hz): 1%.
  EXPECT_NEAR(*c.effort_stepping_Nm, e_step, 0.01 * e_step);
  EXPECT_NEAR(*c.effort.x, (e_step - 2) / 2, 0.01 * e_step / 2);
}

TEST(Metrics, WorkTermIsThePositiveWorkPerStepOverTheHoldCarriedOneStep) {
  // 10 N along +x on both hands; the hands move +0.1 m/s for 1 s of the stepping time and back
  // for 1 s: positive work 2 hands x 10 N x 0.1 m = 2 J over 3 steps; the soles travel 0.2 m per
  // step; x = (2/3) / (20 N x 0.2 m) = 1/6.
  HandBuilt b;
  b.hand_x = [](double t) { return 0.1 * std::clamp(t - 2.0, 0.0, 1.0) - 0.1 * std::clamp(t - 3.0, 0.0, 1.0); };
  // (2.0 .. 4.0 s lies inside the stepping time.)
  const ComfortTerms c = *b.metrics().comfort_terms;
  EXPECT_NEAR(*c.positive_work_per_step_J, 2.0 / 3, 1e-9);
  EXPECT_NEAR(*c.step_length_m, 0.2, 1e-12);
  EXPECT_NEAR(*c.work.x, 1.0 / 6, 1e-9);
}

TEST(Metrics, BalanceTermIsTheHandsPushOnTheCapturePointOverTheAnkleStrategysReach) {
  // Hold: 10 N along +x on each hand. In the stepping time 15 N on each for 0.3 s: an excess of
  // 10 N (vector sum). Within the 0.2-s ankle-strategy window the capture point drifts by
  // 10 N x 0.2 s / (m omega), m = 65 kg (TrialParams' default follower), omega = sqrt(g / 0.9 m).
  HandBuilt b;
  b.force = [](double t) { return t >= 2.3 - 1e-9 && t < 2.6 - 1e-9 ? 15.0 : 10.0; };
  b.dcm_error = [](double t) { return t > 3.0 && t < 3.2 ? 0.01 : 0.001; };
  const ComfortTerms c = *b.metrics().comfort_terms;
  ASSERT_EQ(b.p.partner.body.mass_kg, 65.0);
  const double push = 10 * 0.2 / (65 * std::sqrt(9.81 / kPelvisZ));
  EXPECT_NEAR(*c.hand_push_dcm_m, push, 1e-12);
  EXPECT_NEAR(*c.balance.x, push / 0.02, 1e-10);
  // The follower's own tracking error is reported beside it, not scored (it holds the jumps of
  // its plan at its decisions).
  EXPECT_NEAR(*c.max_dcm_error_m, 0.01, 1e-15);
  // The hold force itself pushes nothing.
  b.force = [](double) { return 10.0; };
  EXPECT_NEAR(*b.metrics().comfort_terms->balance.x, 0.0, 1e-12);
}

TEST(Metrics, TimingTermIsTheExcessImpulseInSwingOrBeforeDeciding) {
  // An excess of 5 N on each hand for [2.35, 2.55) s: inside the follower's first swing
  // (2.305 -> 2.905 s); 20 samples x 0.01 s x 2 hands x 5 N = 2 N s over 3 steps, over 20 N x 1 s.
  HandBuilt b;
  b.force = [](double t) { return t >= 2.35 - 1e-9 && t < 2.55 - 1e-9 ? 15.0 : 10.0; };
  ComfortTerms c = *b.metrics().comfort_terms;
  EXPECT_NEAR(*c.timing_impulse_per_step_Ns, 2.0 / 3, 1e-9);
  EXPECT_NEAR(*c.timing.x, (2.0 / 3) / 20, 1e-9);
  // The same pull while the follower stands, decided, and the robot is in double support
  // ([2.95, 3.0) s: after its landing at 2.905, before the robot's 3.005 lift-off) is no conflict.
  b.force = [](double t) { return t >= 2.95 - 1e-9 && t < 3.0 - 1e-9 ? 15.0 : 10.0; };
  c = *b.metrics().comfort_terms;
  EXPECT_NEAR(*c.timing_impulse_per_step_Ns, 0.0, 1e-12);
  // Between the robot's lift-off (3.005) and the follower's decision (3.205) it is.
  b.force = [](double t) { return t >= 3.05 - 1e-9 && t < 3.15 - 1e-9 ? 15.0 : 10.0; };
  EXPECT_NEAR(*b.metrics().comfort_terms->timing_impulse_per_step_Ns, 10 * 0.01 * 2 * 5.0 / 3, 1e-9);
}

// The smoothness reference: without the filter's effect (a fine rate, a cutoff far above the
// movement's content) it is the closed form 720 A^2 / T^5 (Flash & Hogan 1985); at duet's
// 100 Hz and 10 Hz it is less (the movement's jerk steps at its ends are smoothed).
TEST(Metrics, MinimumJerkReferenceMeetsItsClosedForm) {
  const double A = 0.1, T = 0.6, closed = 720 * A * A / std::pow(T, 5);
  // 1 %: the jerk steps at the ends are spread over the 200-Hz filter's few samples.
  EXPECT_NEAR(calcMinimumJerkSquaredJerk(A, T, 2000, 200), closed, 0.01 * closed);
  EXPECT_LT(calcMinimumJerkSquaredJerk(A, T, 100, 10), closed);
  EXPECT_NEAR(calcMinimumJerkSquaredJerk(2 * A, T, 100, 10), 4 * calcMinimumJerkSquaredJerk(A, T, 100, 10), 1e-9);
}

// The smoothness term's ratio: the hands' squared jerk over that of a minimum-jerk movement of
// the follower's own COM in each step (720 A^2 / T^5). Hands carried along the COM's own
// minimum-jerk path give 1 (term 0); a 7-Hz tremor of amplitude a adds its closed form
// a^2 w^6 T / 2 per window, whatever the hands' speed.
TEST(Metrics, SmoothnessTermIsTheHandsJerkOverTheFollowersOwnMovement) {
  HandBuilt b;
  // The COM moves 0.1 m on a minimum-jerk path in each follower swing window [td + 0.1,
  // td + 0.1 + kSwing] (HandBuilt's follower lifts off 0.3 s after the robot).
  const double A = 0.1;
  auto mj = [&](double t) {
    double x = 0;
    for (double lift : kLift) {
      const double s = std::clamp((t - (lift + 0.3)) / kSwing, 0.0, 1.0);
      x += A * s * s * s * (10 - 15 * s + 6 * s * s);
    }
    return x;
  };
  b.com_x = mj;
  b.hand_x = mj;
  TrialMetrics m = b.metrics();
  ASSERT_TRUE(m.human_hand_jerk_ratio);
  // The same path through the same filter and differences as the reference: 1 but for the
  // windows' edges, which fall 5 ms off the 10-ms sample grid (0.3 %).
  EXPECT_NEAR(*m.human_hand_jerk_ratio, 1.0, 0.01);
  EXPECT_NEAR(*m.comfort_terms->smoothness.x, std::max(0.0, *m.human_hand_jerk_ratio - 1), 1e-12);
  const double a = 0.002, w = 2 * M_PI * 7;
  b.hand_x = [&](double t) { return mj(t) + a * std::sin(w * t); };
  m = b.metrics();
  // The zero-lag 2nd-order Butterworth at 10 Hz passes 7 Hz at 1 / (1 + 0.7^4) in amplitude,
  // and three central differences at 100 Hz at (sin(w dt) / (w dt))^3.
  const double wdt = w * 0.01;
  const double gain = 1 / (1 + std::pow(7.0 / 10.0, 4)) * std::pow(std::sin(wdt) / wdt, 3);
  const double reference = calcMinimumJerkSquaredJerk(A, kSwing, 100, 10);
  const double expected = 1 + gain * gain * (a * a * std::pow(w, 6) * kSwing / 2) / reference;
  // 10 %: a window holds 4.2 tremor periods, so its cos^2 mean is 1/2 only to ~4 %, and the
  // filter's edges (the trial's start and end) are outside the windows.
  EXPECT_NEAR(*m.human_hand_jerk_ratio, expected, 0.1 * expected);
  // Half the hands' speed with the same tremor: the term does not change (LDLJ's would).
  b.com_x = [&](double t) { return mj(t); };
  const double with_speed = *m.human_hand_jerk_ratio;
  b.hand_x = [&](double t) { return 0.5 * mj(t) + a * std::sin(w * t); };
  EXPECT_NEAR(*b.metrics().human_hand_jerk_ratio, with_speed, 0.05 * with_speed);
}

TEST(Metrics, ComfortIsTheMeanOfTheTermsAndZeroAfterAFall) {
  HandBuilt b;
  b.force = [](double t) { return inStepping(t) ? 15.0 : 10.0; };
  TrialMetrics m = b.metrics();
  const ComfortTerms& c = *m.comfort_terms;
  double sum = 0;
  int n = 0;
  for (const ComfortTerm* t : c.all())
    if (t->value()) sum += *t->value(), ++n;
  ASSERT_GE(n, 6);  // the still hands have no smoothness (LDLJ of a path that does not move)
  EXPECT_EQ(*c.interruption.value(), 1.0);
  EXPECT_NEAR(*m.comfort_proxy, sum / n, 1e-12);
  b.build();
  b.r.follower.fell = true;
  EXPECT_EQ(*computeMetrics(b.r, b.p, b.frames).comfort_proxy, 0.0);
  // A safety stop is one term among the others: its value 0 replaces 1 in the mean.
  b.build();
  b.r.safety_stop = true;
  EXPECT_NEAR(*computeMetrics(b.r, b.p, b.frames).comfort_proxy, (sum - 1) / n, 1e-12);
}

TEST(Metrics, ConfidenceIsTheDecidedPosteriorDiscountedByHesitation) {
  const double rt = calcChoiceReactionTime(6);
  HandBuilt b;  // decided 0.6, commit 0.8, review 0.9, hesitation 0.1 s on every step
  TrialMetrics m = b.metrics();
  ASSERT_TRUE(m.confidence_proxy);
  EXPECT_NEAR(*m.confidence_proxy, 0.6 * std::exp(-0.1 / rt), 1e-12);
  const ConfidenceTerms& c = *m.confidence_terms;
  EXPECT_EQ(c.steps, 3);
  EXPECT_EQ(c.reviewed_steps, 3);
  EXPECT_NEAR(*c.mean_decided_posterior, 0.6, 1e-12);
  EXPECT_NEAR(*c.mean_review_posterior, 0.9, 1e-12);
  EXPECT_NEAR(*c.mean_commit_posterior, 0.8, 1e-12);
  EXPECT_NEAR(*c.mean_hesitation_s, 0.1, 1e-9);
  EXPECT_EQ(c.corrected_steps, 0);
  // What it learnt after deciding does not count: neither the review nor the commit.
  b.reviews = false;
  b.commit = 0.99;
  EXPECT_NEAR(*b.metrics().confidence_proxy, 0.6 * std::exp(-0.1 / rt), 1e-12);
  // A record without decided_posterior: the Decision's own posterior (0.5) stands in.
  b.decided = std::nan("");
  EXPECT_NEAR(*b.metrics().confidence_proxy, 0.5 * std::exp(-0.1 / rt), 1e-12);
  b.decided = 0.6;
  // A missed step counts 0: the follower did not know what step to take in time.
  b.reviews = true;
  b.missed_last = true;
  m = b.metrics();
  EXPECT_NEAR(*m.confidence_proxy, 2 * 0.6 * std::exp(-0.1 / rt) / 3, 1e-12);
  EXPECT_EQ(m.confidence_terms->missed_steps, 1);
  // Longer deliberation, less certainty (Kiani, Corthell & Shadlen 2014).
  b.missed_last = false;
  b.hesitation = 0.5;
  EXPECT_NEAR(*b.metrics().confidence_proxy, 0.6 * std::exp(-0.5 / rt), 1e-12);
  // Waiting for the leader's timing before the percept that lets it start is no doubt about
  // the step: it is reported, not discounted.
  b.hesitation = 0.1;
  b.wait = 0.3;
  m = b.metrics();
  EXPECT_NEAR(*m.confidence_proxy, 0.6 * std::exp(-0.1 / rt), 1e-12);
  EXPECT_NEAR(*m.confidence_terms->mean_wait_s, 0.4, 1e-9);
  EXPECT_NEAR(*m.confidence_terms->mean_hesitation_s, 0.1, 1e-9);
}

TEST(Metrics, AChangedMindIsACorrectedStep) {
  HandBuilt b;
  b.build();
  for (auto& e : b.r.events)
    if (e.kind == EventKind::Decision && e.t < 2.5) e.box_step = 4;  // step 1's  // chose 4, committed to 1
  const TrialMetrics m = computeMetrics(b.r, b.p, b.frames);
  EXPECT_EQ(m.confidence_terms->corrected_steps, 1);
}

TEST(Metrics, WithoutTheFollowerItsMetricsAreNull) {
  HandBuilt b;
  b.build();
  b.r.follower = FollowerFigures{};
  for (auto& s : b.r.samples) s.follower.reset();
  const TrialMetrics m = computeMetrics(b.r, b.p, b.frames);
  EXPECT_EQ(m.partner, "none");
  EXPECT_FALSE(m.comfort_proxy);
  EXPECT_FALSE(m.confidence_proxy);
  const nlohmann::json j = toJson(m);
  EXPECT_TRUE(j.at("comfort_proxy").is_null());
  EXPECT_TRUE(j.at("confidence_proxy").is_null());
  EXPECT_TRUE(j.at("comfort_terms").at("force").at("x").is_null());
  EXPECT_TRUE(j.at("confidence_terms").at("steps").is_null());
  EXPECT_TRUE(j.at("work_on_human_J").is_null());
}

TEST(Metrics, TheRobotHandChannelIsMeasuredFromTheCueOnset) {
  // The left hand moves 5 cm along +y (step 1 of the box step is not lateral: agreement is
  // whatever cos gives) within step 1's window [1.605, 2.005]; crossing 1 cm at 1.76 s.
  HandBuilt b;
  b.robot_hand_y = [](double t) { return 0.05 * std::clamp((t - 1.7) / 0.3, 0.0, 1.0); };
  const TrialMetrics m = b.metrics();
  ASSERT_TRUE(m.haptic_displacement.present);
  // Step 1: 5 cm; steps 2 (right hand) and 3 (left, already there): 0. Mean 5/3 cm.
  EXPECT_NEAR(m.haptic_displacement.magnitude, 0.05 / 3, 1e-9);
  EXPECT_EQ(m.haptic_displacement.detected_steps, 1);
  EXPECT_NEAR(*m.haptic_displacement.lead_s, 2.005 - 1.76, 0.0101);  // to the sample
  EXPECT_EQ(m.audio.detected_steps, 0);
  EXPECT_FALSE(m.audio.lead_s);
}

}  // namespace
