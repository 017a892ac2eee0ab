// The upper-body controller (method.md §3) on hand-computed inputs: admittance, impedance and
// their sum, the contact thresholds, the F_app axis release, the 1/n_h Jacobian-transpose
// average, the gain ramps and the targets' transitions, the G_J^i lowering and the velocity
// and position clamps; parameter validation (test_upper_body_reemc.cpp: the same on the real
// REEM-C).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "duet/input_error.h"
#include "duet/robot/robot.h"
#include "duet/robot/upper_body.h"
#include "duet/robot/upper_body_task.h"
#include "support/upper_body_test_support.h"

namespace {

using duet::InputError;
using duet::robot::GainRamp;
using duet::robot::HandInput;
using duet::robot::HandJacobian;
using duet::robot::kUpperBodyJoints;
using duet::robot::TargetRamp;
using duet::robot::UpperBodyController;
using duet::robot::UpperBodyParams;
using duet::robot::UpperBodyTargets;
using duet::robot::UpperBodyVector;
using duet::robot::Vector6d;
using Hands = std::array<HandInput, 2>;
using duet::test::idleHands;
using duet::test::kPeriod;
using duet::test::vec6;

// Hand-computed expectations involve a few products and sums of O(1..100) numbers: exact up to
// a few ulps (~1e-14); 1e-12 leaves margin and would still catch any wrong term (>= 1e-3).
constexpr double kTol = 1e-12;

const UpperBodyVector kZero = UpperBodyVector::Zero();

/// A posture well inside the limits (elbows bent) so no position clamp acts by accident.
UpperBodyVector midPosture() {
  UpperBodyVector q = UpperBodyVector::Zero();
  q[5] = q[12] = 1.0;  // arm_left_4, arm_right_4 (lower limit 0)
  return q;
}

void expectNear(const Vector6d& got, const Vector6d& want, const std::string& what) {
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(got[i], want[i], kTol) << what << " [" << i << "]";
}

// ---- GainRamp ----

TEST(GainRamp, StartMidpointTarget) {
  const double tt = 0.5;
  GainRamp r(1.0, tt);
  EXPECT_EQ(r.value(0.0), 1.0);
  r.setTarget(0.2, 2.0);
  EXPECT_NEAR(r.value(2.0), 1.0, kTol);            // start
  EXPECT_NEAR(r.value(2.0 + tt / 2), 0.6, kTol);   // s(1/2) = 1/2: midway between 1 and 0.2
  EXPECT_NEAR(r.value(2.0 + tt), 0.2, kTol);       // target
  EXPECT_NEAR(r.value(5.0), 0.2, kTol);            // stays
  // s(1/4) = 3/16 - 2/64 = 5/32
  EXPECT_NEAR(r.value(2.0 + tt / 4), 1.0 - 0.8 * 5.0 / 32.0, kTol);
  EXPECT_FALSE(r.settled(2.0 + tt / 2));
  EXPECT_TRUE(r.settled(2.0 + tt));
}

TEST(GainRamp, RetargetMidRampStartsFromCurrentValue) {
  const double tt = 0.5;
  GainRamp r(1.0, tt);
  r.setTarget(0.0, 0.0);
  const double v_mid = r.value(0.25);  // 0.5
  ASSERT_NEAR(v_mid, 0.5, kTol);
  r.setTarget(1.0, 0.25);  // back up before the first ramp is done
  EXPECT_NEAR(r.value(0.25), v_mid, kTol);                 // no jump
  EXPECT_NEAR(r.value(0.25 + tt / 2), 0.75, kTol);         // midway from 0.5 to 1
  EXPECT_NEAR(r.value(0.25 + tt), 1.0, kTol);
  // The same target again does not restart the ramp.
  GainRamp q(1.0, tt);
  q.setTarget(0.0, 0.0);
  q.setTarget(0.0, 0.25);
  EXPECT_NEAR(q.value(0.5), 0.0, kTol);
}

TEST(GainRamp, ZeroTransitionIsAStepAndNegativeIsRejected) {
  GainRamp r(1.0, 0.0);
  r.setTarget(0.0, 1.0);
  EXPECT_EQ(r.value(0.999), 1.0);
  EXPECT_EQ(r.value(1.0), 0.0);
  try {
    GainRamp bad(1.0, -0.1);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "controller.transition_s: -0.1 must be >= 0");
  }
}

// ---- TargetRamp: the targets move along the gains' transition law ----

/// Targets a cue might ask for: the left hand `dx` (m) forward and turned `yaw` (rad) about z,
/// F_app on its x axis, the joint targets shifted by `dq` (rad).
UpperBodyTargets cueTargets(double dx, double yaw, double f, double dq) {
  UpperBodyTargets t;
  t.X_d[0].translation() = Eigen::Vector3d(0.35 + dx, 0.2, 0.9);
  t.X_d[0].linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.X_d[1].translation() = Eigen::Vector3d(0.35, -0.2, 0.9);
  t.F_app[0][0] = f;
  t.q_d = midPosture() + UpperBodyVector::Constant(dq);
  return t;
}

double yawOf(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

TEST(TargetRamp, HalfwayAtHalfTheTransitionAndTheGoalAfterIt) {
  const double tt = 0.5, t0 = 3.0;
  TargetRamp r(cueTargets(0, 0, 0, 0), tt);
  const UpperBodyTargets goal = cueTargets(0.05, 0.4, 1.5, 0.1);
  r.setGoal(goal, t0);
  const UpperBodyTargets start = r.commanded(t0), mid = r.commanded(t0 + tt / 2);
  EXPECT_EQ(start.X_d[0].translation().x(), 0.35);  // s(0) = 0: the old targets, no jump
  // s(1/2) = 1/2 exactly: position, wrench and q_d halfway; the slerp's angle halfway.
  EXPECT_NEAR(mid.X_d[0].translation().x(), 0.35 + 0.025, kTol);
  EXPECT_NEAR(yawOf(mid.X_d[0]), 0.2, kTol);
  EXPECT_NEAR(mid.F_app[0][0], 0.75, kTol);
  EXPECT_NEAR(mid.q_d[3], 0.05, kTol);
  EXPECT_EQ(mid.X_d[1].matrix(), goal.X_d[1].matrix());  // the other hand did not change
  // From t0 + t_t on: the goal itself, bit for bit (F_app's zero axes stay exactly zero).
  const UpperBodyTargets end = r.commanded(t0 + tt);
  EXPECT_EQ(end.X_d[0].matrix(), goal.X_d[0].matrix());
  EXPECT_EQ(end.F_app[0], goal.F_app[0]);
  EXPECT_EQ(end.q_d, goal.q_d);
}

// The commanded position's velocity by central differences over h: for the cubic p(t) the
// difference quotient is exact up to h^2/6 |p'''| = h^2/6 * 12 |dx| / t_t^3 = 8e-11 m/s (and
// round-off ~1e-17 m / h = 1e-12 m/s): 1e-9 m/s leaves margin, a wrong profile is >= 1e-4 off.
TEST(TargetRamp, VelocityIsMinJerkPeakingAtHalfTheTransition) {
  const double tt = 0.5, t0 = 1.0, dx = 0.05, h = 1e-5;
  TargetRamp r(cueTargets(0, 0, 0, 0), tt);
  r.setGoal(cueTargets(dx, 0.4, 0, 0), t0);
  auto x = [&](double t) { return r.commanded(t).X_d[0].translation().x(); };
  auto v = [&](double t) { return (x(t + h) - x(t - h)) / (2 * h); };
  double peak = 0, t_peak = 0;
  for (int k = 1; k < 100; ++k) {
    const double t = t0 + tt * k / 100.0;
    EXPECT_NEAR(v(t), r.rates(t).V_d[0][0], 1e-9) << "tau " << k / 100.0;  // rates() is d/dt
    EXPECT_NEAR(r.rates(t).V_d[0][5], 0.4 / dx * r.rates(t).V_d[0][0], 1e-12);  // yaw, same s'
    if (v(t) > peak) peak = v(t), t_peak = t;
  }
  EXPECT_NEAR(peak, 1.5 * dx / tt, 1e-9);  // s'(1/2) = 1.5 / t_t
  EXPECT_NEAR(t_peak, t0 + tt / 2, 1e-12);
  // Zero velocity at both ends: a straddling difference sees only s(h) ~ 3 h^2 / t_t^2, i.e.
  // at most 1.5 dx h / t_t^2 = 3e-6 m/s, where a linear ramp would show dx / (2 t_t) = 0.05.
  const double end_bound = 1.5 * dx * h / (tt * tt) * 1.01;
  EXPECT_LT(std::abs(v(t0)), end_bound);
  EXPECT_LT(std::abs(v(t0 + tt)), end_bound);
  EXPECT_EQ(r.rates(t0 + tt).V_d[0], Vector6d::Zero());
  EXPECT_EQ(r.rates(t0 - h).V_d[0], Vector6d::Zero());
}

TEST(TargetRamp, ChangeMidTransitionStartsFromTheCommandedValue) {
  const double tt = 0.5, h = 1e-6;
  TargetRamp r(cueTargets(0, 0, 0, 0), tt);
  r.setGoal(cueTargets(0.05, 0.4, 1.5, 0.1), 0.0);  // a cue's onset
  const double t1 = 0.3 * tt;
  const UpperBodyTargets before = r.commanded(t1), just_before = r.commanded(t1 - h);
  r.setGoal(cueTargets(0, 0, 0, 0), t1);  // and back before it is reached
  const UpperBodyTargets after = r.commanded(t1), just_after = r.commanded(t1 + h);
  EXPECT_EQ(after.X_d[0].matrix(), before.X_d[0].matrix());  // no jump: the same value
  EXPECT_EQ(after.F_app[0], before.F_app[0]);
  EXPECT_EQ(after.q_d, before.q_d);
  // Continuous across the change: over 2h the position moves at most the peak speed times 2h.
  EXPECT_LT(std::abs(just_after.X_d[0].translation().x() - just_before.X_d[0].translation().x()),
            1.5 * 0.05 / tt * 2 * h);
  // The new transition runs its own t_t from t1: halfway from where it left at t1 + t_t / 2.
  const double x1 = before.X_d[0].translation().x();
  EXPECT_NEAR(r.commanded(t1 + tt / 2).X_d[0].translation().x(), (x1 + 0.35) / 2, kTol);
  EXPECT_EQ(r.commanded(t1 + tt).X_d[0].translation().x(), 0.35);
  // Asking for the current goal again does not restart it.
  r.setGoal(cueTargets(0, 0, 0, 0), t1 + tt / 4);
  EXPECT_NEAR(r.commanded(t1 + tt / 2).X_d[0].translation().x(), (x1 + 0.35) / 2, kTol);
}

TEST(TargetRamp, ZeroTransitionIsAStepAndNegativeIsRejected) {
  TargetRamp r(cueTargets(0, 0, 0, 0), 0.0);
  r.setGoal(cueTargets(0.05, 0, 0, 0), 1.0);
  EXPECT_EQ(r.commanded(0.999).X_d[0].translation().x(), 0.35);
  EXPECT_EQ(r.commanded(1.0).X_d[0].translation().x(), 0.35 + 0.05);
  try {
    TargetRamp bad(cueTargets(0, 0, 0, 0), -0.1);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "controller.transition_s: -0.1 must be >= 0");
  }
}

// ---- parameters ----

std::string validationMessage(const UpperBodyParams& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(UpperBodyParams, DefaultsAreValidAndAsDocumented) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  EXPECT_EQ(validationMessage(p), "");
  EXPECT_EQ(p.eps_force_N, 5.0);
  EXPECT_EQ(p.eps_moment_Nm, 1.5);
  EXPECT_EQ(p.transition_s, 0.5);
  EXPECT_EQ(p.gji_min_torso, 0.6);
  EXPECT_EQ(p.gji_min_other, 0.0);
  expectNear(p.G_T, Vector6d::Constant(0.1), "G_T");
  expectNear(p.K_PT, vec6(40, 40, 40, 10, 10, 10), "K_PT");
  expectNear(p.K_DT, vec6(2, 2, 2, 0.5, 0.5, 0.5), "K_DT");
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    EXPECT_EQ(p.K_PJ[k], 15.0);
    EXPECT_EQ(p.K_DJ[k], 0.5);
    EXPECT_EQ(p.velocity_limit[k], k < 2 ? 1.0 : 1.5) << duet::robot::upperBodyJointNames()[k];
  }
}

TEST(UpperBodyParams, BadValuesNameTheirKey) {
  const UpperBodyParams good = UpperBodyParams::reemcDefaults();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*edit)(UpperBodyParams&, double);
    double value;
    const char* message;
  };
  const Case cases[] = {
      {[](UpperBodyParams& p, double v) { p.eps_force_N = v; }, -1,
       "controller.eps_force_N: -1 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.eps_moment_Nm = v; }, nan,
       "controller.eps_moment_Nm: nan is not a finite number"},
      {[](UpperBodyParams& p, double v) { p.transition_s = v; }, -0.5,
       "controller.transition_s: -0.5 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.gji_min_torso = v; }, 1.5,
       "controller.gji_min_torso: 1.5 must lie in [0, 1]"},
      {[](UpperBodyParams& p, double v) { p.gji_min_other = v; }, -0.1,
       "controller.gji_min_other: -0.1 must lie in [0, 1]"},
      {[](UpperBodyParams& p, double v) { p.ft_lowpass_hz = v; }, -10,
       "controller.ft_lowpass_hz: -10 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.contact_force_N = v; }, -1,
       "controller.contact_force_N: -1 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.K_PT[5] = v; }, -2,
       "controller.K_PT[rz]: -2 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.G_T[0] = v; }, std::numeric_limits<double>::infinity(),
       "controller.G_T[x]: inf is not a finite number"},
      {[](UpperBodyParams& p, double v) { p.K_DJ[2] = v; }, -1,
       "controller.K_DJ[arm_left_1_joint]: -1 must be >= 0"},
      {[](UpperBodyParams& p, double v) { p.velocity_limit[15] = v; }, 0,
       "controller.velocity_limit[arm_right_7_joint]: 0 must be > 0"},
      {[](UpperBodyParams& p, double v) { p.lower[0] = v; }, 2,
       "controller.lower[torso_1_joint]: 2 must be <= controller.upper[torso_1_joint] 1.309"},
  };
  for (const Case& c : cases) {
    UpperBodyParams p = good;
    c.edit(p, c.value);
    EXPECT_EQ(validationMessage(p), c.message);
    EXPECT_THROW(UpperBodyController(p, midPosture(), kPeriod), InputError) << c.message;
  }
}

TEST(UpperBodyController, RejectsStartOutsideLimitsAndNonFiniteInput) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyVector q0 = midPosture();
  q0[1] = 1.0;  // torso pitch upper limit 0.785
  EXPECT_THROW(UpperBodyController(p, q0, kPeriod), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_m[0] = nan;
  EXPECT_THROW(c.step(0, h, kZero, kZero), std::invalid_argument);
  EXPECT_NO_THROW(c.step(0, idleHands(), kZero, kZero));
  h = idleHands();
  h[1].J(2, 3) = nan;  // both hands always enter the sum: every input must be finite
  EXPECT_THROW(c.step(0.002, h, kZero, kZero), std::invalid_argument);
  UpperBodyVector qt = kZero;
  qt[7] = nan;
  EXPECT_THROW(c.step(0.002, idleHands(), qt, kZero), std::invalid_argument);
  EXPECT_EQ(c.qCommand(), midPosture());  // one good tick at rest, then unchanged
}

// ---- task-space laws ----

/// Distinct gains per axis so that a swapped axis shows.
UpperBodyParams distinctGains() {
  UpperBodyParams p = UpperBodyParams::reemcDefaults();
  p.G_T = vec6(0.1, 0.2, 0.3, 0.4, 0.5, 0.6);
  p.K_PT = vec6(10, 20, 30, 1, 2, 3);
  p.K_DT = vec6(1, 2, 3, 0.1, 0.2, 0.3);
  return p;
}

/// A 6 x 16 Jacobian with a few known entries (columns 2, 3, 8 = arm_left_1, _2, _7).
HandJacobian sparseJacobian() {
  HandJacobian J = HandJacobian::Zero();
  J(0, 2) = 0.3;   // x velocity per rad of arm_left_1
  J(2, 3) = -0.4;  // z velocity per rad of arm_left_2
  J(1, 3) = 0.2;   // y velocity per rad of arm_left_2
  J(5, 8) = 1.0;   // z rotation per rad of arm_left_7
  return J;
}

TEST(UpperBodyController, AdmittanceImpedanceAndTheirSum) {
  const UpperBodyParams p = distinctGains();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_m = vec6(1, 2, -2, 0.3, -0.2, 0.1);  // |f| = 3 N < 5, |m| = 0.374 N m < 1.5: no contact
  h[0].X_err = vec6(0.01, -0.02, 0.03, 0.1, 0.0, -0.2);
  h[0].V_err = vec6(0.1, 0.2, -0.1, 0.0, 1.0, 0.5);
  h[0].J = sparseJacobian();
  c.step(0.0, h, kZero, kZero);
  const auto& s = c.status().hand[0];
  EXPECT_FALSE(s.above_eps);
  expectNear(s.K_scale, Vector6d::Ones(), "K_scale");
  // F_adm = G_T F_m
  expectNear(s.F_adm, vec6(0.1, 0.4, -0.6, 0.12, -0.1, 0.06), "F_adm");
  // F_imp = -K_PT X~ - K_DT dX~, axis by axis:
  //   x: -10*0.01 - 1*0.1 = -0.2      y: -20*(-0.02) - 2*0.2 = 0
  //   z: -30*0.03 - 3*(-0.1) = -0.6   rx: -1*0.1 - 0.1*0 = -0.1
  //   ry: -2*0 - 0.2*1 = -0.2         rz: -3*(-0.2) - 0.3*0.5 = 0.45
  expectNear(s.F_imp, vec6(-0.2, 0.0, -0.6, -0.1, -0.2, 0.45), "F_imp");
  expectNear(s.F_d, vec6(-0.1, 0.4, -1.2, 0.02, -0.3, 0.51), "F_d");
  // tau_adm = J^T F_d (no hand in contact: n_h = 1): only columns 2, 3, 8 are non-zero.
  UpperBodyVector tau = UpperBodyVector::Zero();
  tau[2] = 0.3 * -0.1;             // -0.03
  tau[3] = -0.4 * -1.2 + 0.2 * 0.4;  // 0.56
  tau[8] = 1.0 * 0.51;             // 0.51
  EXPECT_EQ(c.status().n_contact, 0);
  EXPECT_EQ(c.status().share, 1.0);
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    EXPECT_NEAR(c.status().tau_adm[k], tau[k], kTol) << "tau_adm " << k;
    // dq_c = G_J^a tau_adm (q~ = 0), and q_c advanced one period.
    EXPECT_NEAR(c.dqCommand()[k], tau[k], kTol) << "dq_c " << k;
    EXPECT_NEAR(c.qCommand()[k], midPosture()[k] + tau[k] * kPeriod, kTol) << "q_c " << k;
  }
}

TEST(UpperBodyController, JointImpedance) {
  UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  UpperBodyVector qt = UpperBodyVector::Zero(), qdt = UpperBodyVector::Zero();
  qt[0] = 0.02;
  qt[9] = -0.01;
  qdt[0] = 0.1;
  qdt[4] = 0.4;
  c.step(0.0, idleHands(), qt, qdt);
  // -K_PJ q~ - K_DJ dq~ with 15 and 0.5: torso_1: -0.3 - 0.05; arm_left_3: -0.2; arm_right_1: 0.15
  EXPECT_NEAR(c.status().tau_imp[0], -0.35, kTol);
  EXPECT_NEAR(c.status().tau_imp[4], -0.2, kTol);
  EXPECT_NEAR(c.status().tau_imp[9], 0.15, kTol);
  EXPECT_EQ(c.status().n_contact, 0);
  EXPECT_EQ(c.status().tau_adm, kZero);  // idle hands (J = 0): tau_adm = 0
  EXPECT_NEAR(c.dqCommand()[0], -0.35, kTol);  // G_J^i = I without contact
}

/// Runs the controller with the same hands at t = times[i] and records the left hand's
/// scale on axis 0 and F_imp x (X_err x = 0.01 m).
struct ScaleProbe {
  std::vector<double> scale, f_imp_x;
  std::vector<bool> above;
};
ScaleProbe probeScale(const Vector6d& F_m, const std::vector<double>& times) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_m = F_m;
  h[0].X_err[0] = 0.01;
  ScaleProbe out;
  for (double t : times) {
    c.step(t, h, kZero, kZero);
    out.scale.push_back(c.status().hand[0].K_scale[0]);
    out.f_imp_x.push_back(c.status().hand[0].F_imp[0]);
    out.above.push_back(c.status().hand[0].above_eps);
    // Every axis shares the scale (no F_app here).
    for (int i = 1; i < 6; ++i)
      EXPECT_EQ(c.status().hand[0].K_scale[i], c.status().hand[0].K_scale[0]);
  }
  return out;
}

// Times: first tick, t_t/2 after it, t_t after it, well after.
const std::vector<double> kTimes = {1.0, 1.25, 1.5, 2.0};

TEST(UpperBodyController, ForceThreshold) {
  // 4.9 N and 5.1 N along (3, 4, 0)/5, no moment.
  const ScaleProbe below = probeScale(vec6(0.6 * 4.9, 0.8 * 4.9, 0, 0, 0, 0), kTimes);
  const ScaleProbe above = probeScale(vec6(0.6 * 5.1, 0.8 * 5.1, 0, 0, 0, 0), kTimes);
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    EXPECT_FALSE(below.above[i]);
    EXPECT_EQ(below.scale[i], 1.0);
    EXPECT_NEAR(below.f_imp_x[i], -0.4, kTol);  // -40 N/m * 0.01 m
    EXPECT_TRUE(above.above[i]);
  }
  EXPECT_NEAR(above.scale[0], 1.0, kTol);  // the ramp starts at the first tick above
  EXPECT_NEAR(above.scale[1], 0.5, kTol);  // midway, intermediate
  EXPECT_NEAR(above.f_imp_x[1], -0.2, kTol);
  EXPECT_NEAR(above.scale[2], 0.0, kTol);  // released
  EXPECT_NEAR(above.scale[3], 0.0, kTol);
  EXPECT_NEAR(above.f_imp_x[3], 0.0, kTol);
}

TEST(UpperBodyController, MomentThreshold) {
  // 1.4 N m and 1.6 N m about (0, 0.6, 0.8), no force.
  const ScaleProbe below = probeScale(vec6(0, 0, 0, 0, 0.6 * 1.4, 0.8 * 1.4), kTimes);
  const ScaleProbe above = probeScale(vec6(0, 0, 0, 0, 0.6 * 1.6, 0.8 * 1.6), kTimes);
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    EXPECT_FALSE(below.above[i]);
    EXPECT_EQ(below.scale[i], 1.0);
    EXPECT_TRUE(above.above[i]);
  }
  EXPECT_NEAR(above.scale[1], 0.5, kTol);
  EXPECT_GT(above.scale[1], 0.0);
  EXPECT_LT(above.scale[1], 1.0);
  EXPECT_NEAR(above.scale[2], 0.0, kTol);
  EXPECT_NEAR(above.scale[3], 0.0, kTol);
}

TEST(UpperBodyController, ImpedanceReturnsWhenContactEnds) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_m[2] = 8.0;
  c.step(0.0, h, kZero, kZero);
  c.step(0.6, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[2], 0.0, kTol);
  h[0].F_m[2] = 1.0;  // below again from t = 1
  c.step(1.0, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[2], 0.0, kTol);
  c.step(1.25, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[2], 0.5, kTol);
  c.step(1.5, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[2], 1.0, kTol);
  // The other hand never saw contact.
  expectNear(c.status().hand[1].K_scale, Vector6d::Ones(), "right K_scale");
}

TEST(UpperBodyController, AppliedWrenchReleasesItsAxes) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_app = h[0].F_app_goal = vec6(1.5, -1.5, 0, 0, 0, 0);  // HW, diagonal step
  h[0].X_err = Vector6d::Ones();  // so that F_imp = -effective K_PT
  c.step(0.0, h, kZero, kZero);
  c.step(0.25, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[0], 0.5, kTol);  // ramping
  c.step(0.5, h, kZero, kZero);
  const auto& s = c.status().hand[0];
  EXPECT_FALSE(s.above_eps);  // F_app is not a measured wrench
  expectNear(s.K_scale, vec6(0, 0, 1, 1, 1, 1), "K_scale");
  // Effective K_PT = diag(0, 0, k_z, k_rx, k_ry, k_rz) = diag(0, 0, 40, 10, 10, 10).
  expectNear(s.F_imp, -vec6(0, 0, 40, 10, 10, 10), "F_imp (K_PT)");
  expectNear(s.F_d, vec6(1.5, -1.5, -40, -10, -10, -10), "F_d");
  // K_DT the same way.
  h[0].X_err.setZero();
  h[0].V_err = Vector6d::Ones();
  c.step(0.6, h, kZero, kZero);
  expectNear(c.status().hand[0].F_imp, -vec6(0, 0, 2, 0.5, 0.5, 0.5), "F_imp (K_DT)");
  // G_J^i stays I: no measured contact.
  EXPECT_EQ(c.status().G_Ji, UpperBodyVector::Ones());
}

// The cue decides the released axes, not the wrench on its way there: when the cue ends
// (F_app_goal = 0) the gains start back at once while F_app is still ramping down, and a cue's
// onset releases them while F_app is still zero.
TEST(UpperBodyController, AppliedWrenchReleaseFollowsTheCue) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  const double tt = p.transition_s;
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  h[0].F_app_goal = vec6(0, 1.5, 0, 0, 0, 0);  // onset: F_app itself still 0
  c.step(0.0, h, kZero, kZero);
  c.step(tt / 2, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[1], 0.5, kTol);
  c.step(tt, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[1], 0.0, kTol);
  h[0].F_app = vec6(0, 1.0, 0, 0, 0, 0);  // the end: the goal is 0, F_app on its way down
  h[0].F_app_goal.setZero();
  c.step(2.0, h, kZero, kZero);
  c.step(2.0 + tt / 2, h, kZero, kZero);
  EXPECT_NEAR(c.status().hand[0].K_scale[1], 0.5, kTol);
  EXPECT_NEAR(c.status().hand[0].F_d[1], 1.0, kTol);  // F_app still enters F_d
  EXPECT_NEAR(c.status().hand[0].K_scale[0], 1.0, kTol);  // the other axes never changed
}

// ---- joint space ----

TEST(UpperBodyController, JacobianTransposeSharedByTheHandsInContact) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  HandJacobian JL = HandJacobian::Zero(), JR = HandJacobian::Zero();
  JL(0, 0) = 0.5;   // torso yaw moves both hands, oppositely in x
  JR(0, 0) = -0.5;
  JL(1, 2) = 0.4;
  JR(2, 9) = 0.3;
  JL(3, 1) = 1.0;   // torso pitch, rotation rows
  JR(4, 1) = 1.0;
  const Vector6d FL = vec6(1.0, 2.0, 0, 0, 0, 0), FR = vec6(3.0, 0, -1.5, 0, 0, 0);
  // J_L^T F_L: [0]=0.5*1, [2]=0.4*2;  J_R^T F_R: [0]=-0.5*3, [9]=0.3*(-1.5)
  UpperBodyVector tL = UpperBodyVector::Zero(), tR = UpperBodyVector::Zero();
  tL[0] = 0.5;
  tL[2] = 0.8;
  tR[0] = -1.5;
  tR[9] = -0.45;
  // F_d = F_app (X~ = dX~ = 0, F_m = 0); an untared wrist force of 1 N (contact_force_N)
  // puts a hand in contact.
  const Vector6d touch = vec6(0.6, 0, -0.8, 0, 0, 0);
  auto run = [&](bool left, bool right, double t) {
    UpperBodyController c(p, midPosture(), kPeriod);
    Hands h;
    h[0].J = JL;
    h[1].J = JR;
    h[0].F_app = FL;
    h[1].F_app = FR;
    if (left) h[0].F_raw = touch;
    if (right) h[1].F_raw = touch;
    c.step(0.0, h, kZero, kZero);
    if (t > 0) c.step(t, h, kZero, kZero);
    return c.status();
  };
  const double tt = p.transition_s;
  const auto none = run(false, false, tt), left = run(true, false, tt);
  const auto both0 = run(true, true, 0), both_mid = run(true, true, tt / 2), both = run(true, true, tt);
  EXPECT_EQ(none.n_contact, 0);
  EXPECT_EQ(left.n_contact, 1);
  EXPECT_TRUE(left.hand[0].in_contact);
  EXPECT_FALSE(left.hand[0].above_eps);  // touching is not being pushed
  EXPECT_EQ(both.n_contact, 2);
  // 1/n_h ramps from 1 to 1/2 over t_t (smoothstep: 3/4 at t_t/2) when both hands touch.
  EXPECT_EQ(both0.share, 1.0);
  EXPECT_NEAR(both_mid.share, 0.75, kTol);
  EXPECT_NEAR(both.share, 0.5, kTol);
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    EXPECT_NEAR(none.tau_adm[k], tL[k] + tR[k], kTol) << k;  // n_h = max(1, 0)
    EXPECT_NEAR(left.tau_adm[k], tL[k] + tR[k], kTol) << k;  // n_h = 1
    EXPECT_NEAR(both.tau_adm[k], (tL[k] + tR[k]) / 2, kTol) << k;
  }
}

TEST(UpperBodyController, IntegratesAtItsControlPeriod) {
  // q_c is the running sum of dq_c * period at every tick, and the same law at two control
  // periods moves q_c at the same rate (rad/s): the period is a time step, not a gain.
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  const double periods[2] = {0.001, 0.002};
  double moved[2];
  for (int i = 0; i < 2; ++i) {
    UpperBodyController c(p, midPosture(), periods[i]);
    EXPECT_EQ(c.period(), periods[i]);
    UpperBodyVector sum = UpperBodyVector::Zero();
    const long ticks = std::lround(0.2 / periods[i]);
    for (long n = 0; n < ticks; ++n) {
      UpperBodyVector qt = UpperBodyVector::Zero();
      qt[0] = -0.02;              // torso yaw 0.02 rad short of q_d: 0.3 rad/s, inside the clamp
      qt[4] = 0.01 * std::sin(double(n) * periods[i] * 20);
      c.step(double(n) * periods[i], idleHands(), qt, kZero);
      sum += c.dqCommand() * periods[i];
      for (int k = 0; k < kUpperBodyJoints; ++k)
        ASSERT_NEAR(c.qCommand()[k] - midPosture()[k], sum[k], 1e-12) << "tick " << n << " joint " << k;
    }
    moved[i] = c.qCommand()[0] - midPosture()[0];
  }
  EXPECT_NEAR(moved[0], 0.3 * 0.2, 1e-12);  // 0.3 rad/s for 0.2 s at either period
  EXPECT_NEAR(moved[1], 0.3 * 0.2, 1e-12);
  EXPECT_THROW(UpperBodyController(p, midPosture(), 0.0), std::invalid_argument);
  EXPECT_THROW(UpperBodyController(p, midPosture(), std::nan("")), std::invalid_argument);
}

TEST(UpperBodyController, JointImpedanceGainLowersInContact) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  Hands h = idleHands();
  const UpperBodyVector qt = UpperBodyVector::Constant(0.01);  // tau_imp = -0.15 everywhere
  h[1].F_m[0] = 10.0;  // contact at the right hand only
  c.step(0.0, h, qt, kZero);
  EXPECT_EQ(c.status().G_Ji, UpperBodyVector::Ones());  // ramp starts
  c.step(0.25, h, qt, kZero);
  for (int k = 0; k < kUpperBodyJoints; ++k)
    EXPECT_NEAR(c.status().G_Ji[k], k < 2 ? 0.8 : 0.5, kTol) << k;  // midway to 0.6 / 0
  c.step(0.5, h, qt, kZero);
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    EXPECT_NEAR(c.status().G_Ji[k], k < 2 ? 0.6 : 0.0, kTol) << k;
    // dq_c = tau_adm + G_J^i tau_imp, tau_adm = 0 (J = 0)
    EXPECT_NEAR(c.dqCommand()[k], k < 2 ? -0.09 : 0.0, kTol) << k;
  }
  h[1].F_m[0] = 4.0;  // both below from t = 1
  c.step(1.0, h, qt, kZero);
  c.step(1.25, h, qt, kZero);
  for (int k = 0; k < kUpperBodyJoints; ++k)
    EXPECT_NEAR(c.status().G_Ji[k], k < 2 ? 0.8 : 0.5, kTol) << k;
  c.step(1.5, h, qt, kZero);
  EXPECT_EQ(c.status().G_Ji, UpperBodyVector::Ones());
}

TEST(UpperBodyController, VelocityClamp) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyController c(p, midPosture(), kPeriod);
  UpperBodyVector qt = UpperBodyVector::Zero();
  qt[0] = 1.0;    // tau_imp = -15 rad/s, beyond the torso's 1.0
  qt[4] = -0.5;   // +7.5 rad/s, beyond the arm's 1.5
  qt[10] = 0.05;  // -0.75 rad/s, inside
  c.step(0.0, idleHands(), qt, kZero);
  EXPECT_NEAR(c.dqCommand()[0], -1.0, kTol);
  EXPECT_NEAR(c.dqCommand()[4], 1.5, kTol);
  EXPECT_NEAR(c.dqCommand()[10], -0.75, kTol);
  EXPECT_NEAR(c.qCommand()[0], midPosture()[0] - 1.0 * kPeriod, kTol);
  EXPECT_NEAR(c.qCommand()[4], midPosture()[4] + 1.5 * kPeriod, kTol);
}

TEST(UpperBodyController, PositionClamp) {
  const UpperBodyParams p = UpperBodyParams::reemcDefaults();
  UpperBodyVector q0 = midPosture();
  q0[1] = p.upper[1] - 0.0004;  // torso pitch 0.4 mrad below its upper limit
  q0[5] = p.lower[5] + 0.0002;  // arm_left_4 0.2 mrad above its lower limit (0)
  UpperBodyController c(p, q0, kPeriod);
  UpperBodyVector qt = UpperBodyVector::Zero();
  qt[1] = -1.0;  // pushes torso pitch up at the 1.0 rad/s limit: 2 mrad per 2 ms tick
  qt[5] = 1.0;   // pushes arm_left_4 down at 1.5 rad/s
  c.step(0.0, idleHands(), qt, kZero);
  EXPECT_EQ(c.qCommand()[1], p.upper[1]);
  EXPECT_EQ(c.qCommand()[5], p.lower[5]);
  // dq_c agrees with where q_c went: 0.4 mrad / 2 ms, -0.2 mrad / 2 ms.
  EXPECT_NEAR(c.dqCommand()[1], 0.2, 1e-9);  // 1e-9: (upper - (upper - 4e-4)) / 2e-3 loses
  EXPECT_NEAR(c.dqCommand()[5], -0.1, 1e-9);  // ~eps * |q| / period ~ 1e-13 to cancellation
  c.step(0.002, idleHands(), qt, kZero);
  EXPECT_EQ(c.qCommand()[1], p.upper[1]);
  EXPECT_EQ(c.dqCommand()[1], 0.0);
  EXPECT_EQ(c.dqCommand()[5], 0.0);
}

TEST(UpperBodyJoints, GatherScatterFollowEncoderOrder) {
  const auto& names = duet::robot::ReemcNames::joints();
  const auto& idx = duet::robot::upperBodyEncoderIndices();
  for (int k = 0; k < kUpperBodyJoints; ++k)
    EXPECT_STREQ(names[std::size_t(idx[std::size_t(k)])], duet::robot::upperBodyJointNames()[k]);
  std::vector<double> enc(30);
  for (std::size_t i = 0; i < enc.size(); ++i) enc[i] = double(i);
  const UpperBodyVector v = duet::robot::gatherUpperBody(enc);
  for (int k = 0; k < kUpperBodyJoints; ++k) EXPECT_EQ(v[k], idx[std::size_t(k)]);
  std::vector<double> out(30, -1.0);
  duet::robot::scatterUpperBody(v, out);
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out[i], (i < 12 || i == 14 || i == 15) ? -1.0 : double(i)) << i;
  EXPECT_THROW(duet::robot::gatherUpperBody(std::vector<double>(16)), std::invalid_argument);
}

}  // namespace
