// method.md §3's controller on the robot in the contact simulation (robot alone, standing):
// compliance to a push, the gain ramps, and the return to the target after release.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "duet/coupling/simulation.h"
#include "duet/experiments/trial.h"
#include "duet/robot/open_posture.h"
#include "duet/robot/upper_body_task.h"

namespace {

using namespace duet;
using robot::ReemcNames;

struct StandingWithArms {
  explicit StandingWithArms(const robot::UpperBodyParams& p = robot::UpperBodyParams::reemcDefaults())
      : sim(robot::RobotModel::load(robot::defaultRobotUrdf())) {
    std::vector<double> q = experiments::openArmPosture();
    // Knees slightly bent (the standing posture), arms in the open position.
    for (int side = 0; side < 2; ++side) {
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][2])] = -0.3;
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][3])] = 0.6;
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][4])] = -0.3;
    }
    sim.placeStanding(q);
    q_c = q;
    qdot_c.assign(q.size(), 0.0);
    sim.system().realize(sim.getState(), SimTK::Stage::Velocity);
    task = std::make_unique<robot::UpperBodyTask>(sim.robot(), p, sim.getState(), period());
  }
  double period() const { return sim.params().control_period_s; }
  /// Advances `seconds` with the controller in the loop; `each` sees every tick.
  template <class F>
  void run(double seconds, F&& each) {
    const long ticks = std::lround(seconds / sim.params().control_period_s);
    for (long k = 0; k < ticks; ++k)
      sim.advance([&](const robot::RobotSensors& sensors) {
        task->update(sim.getState(), sensors, q_c, qdot_c);
        sim.setCommands(q_c, qdot_c);
        last_sensors = sensors;
        each();
      });
  }
  Eigen::Vector3d handInBase(int side) {
    sim.system().realize(sim.getState(), SimTK::Stage::Velocity);
    return robot::calcHandKinematics(sim.robot(), sim.getState(), side).X_BH.translation();
  }
  coupling::CoSimulation sim;
  std::unique_ptr<robot::UpperBodyTask> task;
  std::vector<double> q_c, qdot_c;
  robot::RobotSensors last_sensors;  ///< read at the start of the latest period
};

TEST(UpperBodyCoupled, HoldsTheHandsStillWithoutContact) {
  StandingWithArms w;
  const Eigen::Vector3d p0 = w.handInBase(0), p1 = w.handInBase(1);
  w.run(2.0, [] {});
  EXPECT_LT((w.handInBase(0) - p0).norm(), 1e-3);  // m: no input, no motion
  EXPECT_LT((w.handInBase(1) - p1).norm(), 1e-3);
}

// The tare averages F_m over [ft_tare_time_s - window, ft_tare_time_s) = [1.2, 1.5) s: a push
// must start after it, or part of it is taken off as bias.
constexpr double kAfterTare_s = 2.0;

/// Both hands' velocity (base frame, relative to the pelvis) as measured, J qdot, and as
/// method.md §3's admittance law predicts it from the measured wrenches once the impedances
/// are released: v = J G_J^a (1/n_h) J^T G_T F, with J the two hands' stacked Jacobians.
struct AdmittanceRate {
  Eigen::Matrix<double, 6, 1> measured, predicted;  // [left v; right v] (m/s)
  double q_c_integral_error = 0;  // max |q_c - q_c0 - sum dq_c dt| over the ticks (rad)
  double command_law_error = 0;   // max |dq_c - (1/n_h) sum J^T G_T F| after the ramps (rad/s)
};

/// Pushes the palms from kAfterTare_s with f_left, f_right (N, world = base when standing)
/// and measures over [t0, t1] s after the push starts (all ramps settled: t0 > t_t). With
/// `integration_period_s` the controller integrates at that period instead of the control
/// period (the time-base defect, for the counterfactual).
AdmittanceRate measureAdmittanceRate(const SimTK::Vec3& f_left, const SimTK::Vec3& f_right, double t0,
                                     double t1, double integration_period_s = 0) {
  robot::UpperBodyParams p = robot::UpperBodyParams::reemcDefaults();
  p.gji_min_torso = 0;  // in contact G_J^i -> 0 on every joint: dq_c is the admittance alone
  StandingWithArms w(p);
  if (integration_period_s > 0)
    w.task = std::make_unique<robot::UpperBodyTask>(w.sim.robot(), p, w.sim.getState(), integration_period_s);
  const double dt = w.period();
  w.run(kAfterTare_s, [] {});
  w.sim.setExternalForce(ReemcNames::hand[0], SimTK::Vec3(0), f_left);
  w.sim.setExternalForce(ReemcNames::hand[1], SimTK::Vec3(0), f_right);
  AdmittanceRate out;
  out.measured.setZero();
  out.predicted.setZero();
  const robot::UpperBodyVector q_c0 = w.task->controller().qCommand();
  robot::UpperBodyVector sum = robot::UpperBodyVector::Zero();
  int samples = 0;
  double t = 0;
  w.run(t1, [&] {
    t += dt;
    const robot::UpperBodyController& c = w.task->controller();
    sum += c.dqCommand() * c.period();
    out.q_c_integral_error = std::max(out.q_c_integral_error, (c.qCommand() - q_c0 - sum).cwiseAbs().maxCoeff());
    if (t < t0) return;
    w.sim.system().realize(w.sim.getState(), SimTK::Stage::Velocity);
    robot::HandKinematics k[2] = {robot::calcHandKinematics(w.sim.robot(), w.sim.getState(), 0),
                                  robot::calcHandKinematics(w.sim.robot(), w.sim.getState(), 1)};
    robot::UpperBodyVector dq = robot::UpperBodyVector::Zero();
    for (int h = 0; h < 2; ++h) dq += k[h].J.transpose() * c.status().hand[std::size_t(h)].F_adm;  // J^T G_T F
    dq /= c.status().n_contact;
    out.command_law_error = std::max(out.command_law_error, (c.dqCommand() - dq).cwiseAbs().maxCoeff());
    for (int h = 0; h < 2; ++h) {
      out.measured.segment<3>(3 * h) += k[h].V_BH.head<3>();
      out.predicted.segment<3>(3 * h) += k[h].J.topRows<3>() * dq;
    }
    ++samples;
  });
  out.measured /= samples;
  out.predicted /= samples;
  return out;
}

// The admittance law's rate on the coupled simulation: both palms pushed (n_h = 2), the hands
// move at J (1/n_h) J^T G_T F. Tolerance 3%: the servo (w = 60 rad/s, zeta = 1, one-tick
// command delay) tracks a changing dq_c with a lag of 2 zeta / w + dt = 35 ms, and dq_c
// changes by ~20% per 0.1 s here as J changes with the arm's motion (printed below).
TEST(UpperBodyCoupled, HandsYieldAtTheAdmittanceLawsRate) {
  const AdmittanceRate r = measureAdmittanceRate({10, 0, 0}, {6, -6, 0}, 0.6, 0.8);
  std::cout << "hand velocity measured " << r.measured.transpose() << " m/s\n"
            << "             predicted " << r.predicted.transpose() << " m/s\n";
  EXPECT_LT(r.q_c_integral_error, 1e-12);  // q_c is the time integral of dq_c at every tick
  EXPECT_LT(r.command_law_error, 1e-9);    // dq_c is the law (round-off of J^T F sums)
  EXPECT_GT(r.predicted.norm(), 0.05);     // a clear motion, not zero against zero
  EXPECT_LT((r.measured - r.predicted).norm(), 0.03 * r.predicted.norm());
}

// Counterfactual: the same check with q_c integrated over half the control period (the
// earlier time-base defect: the q_c step 1 ms at a 2 ms tick) is far off, so the check above
// can catch it.
TEST(UpperBodyCoupled, AHalvedTimeBaseFailsTheRateCheck) {
  const AdmittanceRate r = measureAdmittanceRate({10, 0, 0}, {6, -6, 0}, 0.6, 0.8, 1e-3);
  const double ratio = r.measured.dot(r.predicted) / r.predicted.squaredNorm();
  std::cout << "measured / predicted hand speed with a halved time base: " << ratio << "\n";
  EXPECT_LT(ratio, 0.9);
}

// TR's slew: the torso yaw target stepped by 0.3 rad with the arms' targets solved to keep the
// palms where they are (as a trial's TR cue does); K_PJ q~ = 4.5 rad/s asks for more than the
// limit, so dq_c sits at the velocity limit set in the configuration (0.8 rad/s here, not the
// default 1.0) and the joint, servo-tracked with dq_c as feed-forward, slews at it.
TEST(UpperBodyCoupled, TorsoSlewsAtItsConfiguredVelocityLimit) {
  robot::UpperBodyParams p = robot::UpperBodyParams::reemcDefaults();
  const double limit = 0.8;
  p.velocity_limit.head<robot::kTorsoJoints>().setConstant(limit);
  // A step in q_d (t_t = 0): the clamp from the first tick is the subject here. With the
  // default t_t the target itself moves at most 1.5 * 0.3 / 0.5 = 0.9 rad/s, and K_PJ q~ starts
  // from zero (TargetStep below checks the ramped change).
  p.transition_s = 0;
  StandingWithArms w(p);
  w.run(kAfterTare_s, [] {});
  const auto yaw = std::size_t(w.sim.robot().jointIndex(robot::upperBodyJointNames()[0]));
  const double q0 = w.sim.robot().getJointPositions(w.sim.getState())[yaw];
  std::vector<double> q_start = w.sim.robot().commands();
  q_start[yaw] += 0.3;
  const robot::ArmIkResult ik = robot::solveArms(w.sim.robot(), w.task->getTargets().X_d, q_start);
  ASSERT_TRUE(ik.converged);
  w.task->updTargets().q_d = robot::gatherUpperBody(ik.q);
  // The clamp holds while K_PJ q~ > limit: q~ > 0.053 rad, i.e. for the first ~0.3 s; the
  // plateau is measured from 0.1 s (the servo's 35 ms lag several times over) to 0.25 s.
  double t = 0, plateau_sum = 0, peak = 0;
  int plateau_n = 0;
  w.run(0.25, [&] {
    t += w.period();
    const double dq_c = w.task->controller().dqCommand()[0];
    const double qdot = w.last_sensors.qdot[yaw];
    EXPECT_NEAR(dq_c, limit, 1e-12) << "t " << t;  // clamped from the first tick
    peak = std::max(peak, qdot);
    if (t >= 0.1) {
      plateau_sum += qdot;
      ++plateau_n;
    }
  });
  const double plateau = plateau_sum / plateau_n;
  const double moved = w.sim.robot().getJointPositions(w.sim.getState())[yaw] - q0;
  std::cout << "torso yaw slew " << plateau << " rad/s (peak " << peak << ", limit " << limit
            << "), moved " << moved << " rad in 0.25 s\n";
  EXPECT_NEAR(plateau, limit, 0.01 * limit);  // 1%: a ramp is tracked without error at steady state
  // The servo's error e = q_c - q answers the step in dq_c as a critically damped impulse
  // response, e = v t exp(-w t): qdot = v - de/dt peaks at v (1 + e^-2) = 1.135 v at t = 2/w.
  EXPECT_NEAR(peak, limit * (1 + std::exp(-2.0)), 0.02 * limit);
  // ... and e has decayed by 0.25 s (w t = 15): the joint has moved as far as q_c, 2%.
  EXPECT_NEAR(moved, limit * 0.25, 0.02 * limit * 0.25);
}

/// The left hand's target moved `dx` (m) forward at kAfterTare_s, q_d solved to match (as a
/// trial's HD cue does), with the targets' transition time t_t = `transition_s`; the hand's
/// position error |p - p_d| (against the commanded target, the safety check's) and speed
/// |J qdot| over the following t_t + 1 s.
struct TargetStep {
  double error_before = 0, error_max = 0;  // m
  double speed_peak = 0, t_peak = 0;       // m/s; s after the change
  double moved = 0;                        // m, along x, at the end
  bool ik_converged = false;
};

TargetStep stepHandTarget(double dx, double transition_s) {
  robot::UpperBodyParams p = robot::UpperBodyParams::reemcDefaults();
  p.transition_s = transition_s;
  StandingWithArms w(p);
  w.run(kAfterTare_s, [] {});
  TargetStep out;
  out.error_before = w.task->positionErrors()[0];
  const Eigen::Vector3d p0 = w.handInBase(0);
  robot::UpperBodyTargets targets = w.task->getTargets();
  targets.X_d[0].translation().x() += dx;
  const robot::ArmIkResult ik = robot::solveArms(w.sim.robot(), targets.X_d, w.sim.robot().commands());
  out.ik_converged = ik.converged;
  targets.q_d = robot::gatherUpperBody(ik.q);
  w.task->updTargets() = targets;  // the way TrialCues::switchCue changes them
  double t = 0;
  w.run(transition_s + 1.0, [&] {
    out.error_max = std::max(out.error_max, w.task->positionErrors()[0]);
    w.sim.system().realize(w.sim.getState(), SimTK::Stage::Velocity);
    const double v = robot::calcHandKinematics(w.sim.robot(), w.sim.getState(), 0).V_BH.head<3>().norm();
    if (v > out.speed_peak) out.speed_peak = v, out.t_peak = t;
    t += w.period();
  });
  out.moved = (w.handInBase(0) - p0).x();
  return out;
}

TEST(UpperBodyCoupled, TargetChangeMovesTheHandOverTheTransitionTime) {
  const double dx = 0.05, tt = robot::UpperBodyParams::reemcDefaults().transition_s;  // HD, t_t
  const TargetStep ramp = stepHandTarget(dx, tt);
  const TargetStep snap = stepHandTarget(dx, 0.0);
  std::cout << "target step " << dx << " m: error before " << ramp.error_before << " m, max "
            << ramp.error_max << " m ramped, " << snap.error_max << " m snapped; speed peak "
            << ramp.speed_peak << " m/s at " << ramp.t_peak << " s (min-jerk " << 1.5 * dx / tt
            << " at " << tt / 2 << "), snapped " << snap.speed_peak << " m/s; moved " << ramp.moved
            << " m\n";
  ASSERT_TRUE(ramp.ik_converged && snap.ik_converged);
  // Snapped, the error is the whole step at the switch tick, measured before the hand can
  // move (the safety check's false alarm at a cue switch).
  EXPECT_GT(snap.error_max, snap.error_before + 0.99 * dx);
  // Ramped, the hand trails the moving target: by the servo's lag (2 zeta / w + dt = 35 ms,
  // see HandsYieldAtTheAdmittanceLawsRate) plus the impedance loop's. Bound: twice the servo
  // lag at the target's peak speed, 1.5 dx / t_t * 0.07 s = 10.5 mm, a fifth of the step.
  const double v_peak = 1.5 * dx / tt, lag_bound_s = 2 * 0.035;
  EXPECT_LT(ramp.error_max, ramp.error_before + v_peak * lag_bound_s);
  // The hand's speed follows the min-jerk profile. A lag tau_c lowers the peak of that
  // parabola-topped profile by ~8 (tau_c / t_t)^2 (filtering v = v_max (1 - (2 t' / t_t)^2):
  // y ~ v - tau_c v' + tau_c^2 v''); with tau_c up to the 70 ms above, by <= 16%. A
  // critically damped servo does not overshoot it: 5% for the contact's ripple. The peak comes
  // after t_t / 2, by no more than that lag.
  EXPECT_GT(ramp.speed_peak, (1 - 8 * std::pow(lag_bound_s / tt, 2)) * v_peak);
  EXPECT_LT(ramp.speed_peak, 1.05 * v_peak);
  EXPECT_GE(ramp.t_peak, tt / 2);
  EXPECT_LE(ramp.t_peak, tt / 2 + lag_bound_s);
  // Snapped, the hand is thrown at the servo's and the joint limits' pace instead.
  EXPECT_GT(snap.speed_peak, 2 * v_peak);
  // Arrived, within the arm IK's 1 mm convergence (q_d and X_d agree to that).
  EXPECT_NEAR(ramp.moved, dx, 1e-3);
}

TEST(UpperBodyCoupled, YieldsToAPushThenReturns) {
  StandingWithArms w;
  w.run(kAfterTare_s, [] {});
  const Eigen::Vector3d target = w.handInBase(0);
  // 10 N forward (world = base here), above eps_F = 5 N, on the left palm for 0.8 s.
  w.sim.setExternalForce(ReemcNames::hand[0], SimTK::Vec3(0), SimTK::Vec3(10, 0, 0));
  // The ramp starts at the first tick whose (low-passed) F_m is above eps_F.
  double scale_at_start = -1, scale_at_half = -1, scale_after_ramp = -1;
  long tick = 0, first_above = -1;
  const long half = std::lround(0.25 / w.period());  // ticks from the start to t_t / 2
  w.run(0.8, [&] {
    const auto& hand = w.task->controller().status().hand[0];
    if (first_above < 0 && hand.above_eps) first_above = tick;
    if (first_above >= 0 && tick == first_above) scale_at_start = hand.K_scale[0];
    if (first_above >= 0 && tick == first_above + half) scale_at_half = hand.K_scale[0];
    scale_after_ramp = hand.K_scale[0];
    ++tick;
  });
  // A 10 N step through the 10 Hz low-pass crosses 5 N after ln 2 / (2 pi 10 Hz) = 11 ms.
  EXPECT_NEAR(first_above * w.period(), std::log(2.0) / (2 * SimTK::Pi * 10), 2 * w.period());
  const Eigen::Vector3d moved = w.handInBase(0) - target;
  std::cout << "hand moved " << moved.transpose() << " m under the push\n";
  EXPECT_GT(moved.x(), 0.01) << moved.transpose();
  // The impedance gains ramp down over t_t = 0.5 s (smoothstep): ~1, 1/2, then 0.
  EXPECT_NEAR(scale_at_start, 1.0, 1e-12);
  EXPECT_NEAR(scale_at_half, 0.5, 1e-9);  // smoothstep(1/2), exactly at its tick
  EXPECT_NEAR(scale_after_ramp, 0.0, 1e-9);
  w.sim.clearExternalForces();
  w.run(2.0, [] {});
  EXPECT_LT((w.handInBase(0) - target).norm(), 5e-3);  // back within 2 s (5 mm)
}

// A forearm resting on the palm from the start (6 N forward, 3 N down: the follower's settled
// hold, |f| = 6.7 N > eps_F) is a load, not a push: the tare at 1.5 s takes it off F_m, so
// the arm that had yielded to it returns to its target; without the tare it keeps yielding.
double driftAfterRestingLoad(double tare_window_s, Eigen::Vector3d* bias_f) {
  StandingWithArms w;
  robot::UpperBodyParams p = robot::UpperBodyParams::reemcDefaults();
  p.ft_tare_window_s = tare_window_s;
  w.task = std::make_unique<robot::UpperBodyTask>(w.sim.robot(), p, w.sim.getState(), w.period());
  const Eigen::Vector3d target = w.handInBase(0);
  w.sim.setExternalForce(ReemcNames::hand[0], SimTK::Vec3(0), SimTK::Vec3(6, 0, -3));
  w.run(4.0, [] {});
  if (bias_f) *bias_f = w.task->wrenchBias()[0].head<3>();
  return (w.handInBase(0) - target).norm();
}

TEST(UpperBodyCoupled, TareTakesTheRestingLoadOffTheMeasuredWrench) {
  Eigen::Vector3d bias;
  const double tared = driftAfterRestingLoad(0.3, &bias);
  const double untared = driftAfterRestingLoad(0.0, nullptr);
  std::cout << "hand drift 2.5 s after the tare " << tared << " m, without it " << untared
            << " m; bias " << bias.transpose() << " N\n";
  // The bias is the load as the wrist F/T sees it (base = world when standing level); 1%: the
  // sensor's static accuracy (test_sensors), the base's sway tilts it by far less.
  EXPECT_NEAR(bias.x(), 6.0, 0.06);
  EXPECT_NEAR(bias.z(), -3.0, 0.06);
  EXPECT_NEAR(bias.y(), 0.0, 0.06);
  EXPECT_LT(tared, 5e-3);        // back within 5 mm (the return test's bound)
  EXPECT_GT(untared, 5 * tared);  // still yielding to the load
}

}  // namespace

namespace {

TEST(WrenchLowPass, StepResponseIsTheFirstOrderClosedForm) {
  // A unit step held from the second sample: y_n = 1 - exp(-2 pi f_c n T) exactly (the
  // zero-order-hold discretization), to round-off.
  const double fc = 10, T = 0.002;
  duet::robot::WrenchLowPass lp(fc, T);
  EXPECT_EQ(lp.filter(duet::robot::Vector6d::Zero()), duet::robot::Vector6d::Zero());
  for (int n = 1; n <= 50; ++n) {
    const auto& y = lp.filter(duet::robot::Vector6d::Ones());
    EXPECT_NEAR(y[0], 1 - std::exp(-2 * SimTK::Pi * fc * n * T), 1e-14) << n;
    EXPECT_EQ(y[5], y[0]);
  }
  duet::robot::WrenchLowPass off(0, T);  // 0 Hz: unfiltered
  off.filter(duet::robot::Vector6d::Zero());
  EXPECT_EQ(off.filter(duet::robot::Vector6d::Constant(3.0))[2], 3.0);
  duet::robot::WrenchLowPass first(fc, T);  // the first sample passes: no start-up transient
  EXPECT_EQ(first.filter(duet::robot::Vector6d::Constant(7.0))[1], 7.0);
}

TEST(HandKinematics, JacobianMatchesSimbodysFrameJacobian) {
  // calcHandKinematics builds the 16 columns from the joint axes; Simbody's calcFrameJacobian
  // is the reference (both exact: agreement to round-off).
  auto model = duet::robot::RobotModel::load(duet::robot::defaultRobotUrdf());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const duet::robot::Robot robot(model, matter, false,
                                 SimTK::Transform(SimTK::Rotation(0.3, SimTK::ZAxis), SimTK::Vec3(0.2, 0.1, 0.9)));
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  std::vector<double> q(30);
  for (int i = 0; i < 30; ++i) q[i] = 0.3 * std::sin(1.7 * i + 0.4);
  robot.setJointPositions(s, q);
  system.realize(s, SimTK::Stage::Velocity);
  const SimTK::Rotation R_GB = robot.findLinkTransformInGround(s, duet::robot::ReemcNames::base).R();
  for (int side = 0; side < 2; ++side) {
    const auto k = duet::robot::calcHandKinematics(robot, s, side);
    const auto& palm = robot.built().link(duet::robot::ReemcNames::hand[side]);
    SimTK::Matrix J;
    matter.calcFrameJacobian(s, palm.body, palm.X_BL.p(), J);
    for (int c = 0; c < duet::robot::kUpperBodyJoints; ++c) {
      const auto& j = robot.built().joint(duet::robot::upperBodyJointNames()[c]);
      const int col = matter.getMobilizedBody(j.body).getFirstUIndex(s);
      const SimTK::Vec3 w(J(0, col), J(1, col), J(2, col)), v(J(3, col), J(4, col), J(5, col));
      const SimTK::Vec3 w_B = ~R_GB * w, v_B = ~R_GB * v;
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(k.J(r, c), v_B[r], 1e-12) << "side " << side << " col " << c;
        EXPECT_NEAR(k.J(3 + r, c), w_B[r], 1e-12) << "side " << side << " col " << c;
      }
    }
  }
}

}  // namespace
