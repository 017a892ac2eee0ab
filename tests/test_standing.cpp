// The robot standing on the compliant ground for 10 s (issue acceptance), its convergence in
// the integration step, and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "duet/constants.h"
#include "duet/experiments/standing.h"

#include "support/duet_test_support.h"

namespace {

using duet::experiments::runStanding;
using duet::experiments::StandingParams;
using duet::experiments::StandingResult;

const std::shared_ptr<const duet::robot::RobotModel>& model() { return duet::test::reemc(); }

const StandingResult& tenSeconds() {
  static const StandingResult r = runStanding(model());
  return r;
}

TEST(Standing, HoldsTheStandingPostureForTenSeconds) {
  const StandingResult& r = tenSeconds();
  EXPECT_NEAR(r.duration_s, 10.0, 1e-9);
  EXPECT_LE(r.base_drift_m, 5e-3);  // issue bound
  EXPECT_LT(r.max_trunk_tilt_rad, 0.01);
  EXPECT_LT(r.max_servo_torque_ratio, 1.0);  // every servo within its URDF effort limit
}

TEST(Standing, AnkleSensorsCarryTheWeight) {
  const StandingResult& r = tenSeconds();
  const double weight = r.mass_kg * duet::kGravity;
  EXPECT_NEAR(r.ankle_fz_sum_N / weight, 1.0, 0.01);  // issue: within 1%
  // The same force from the contact model itself: the sensor emulation must agree closely.
  EXPECT_NEAR(r.ankle_fz_sum_N, r.contact_fz_sum_N, 1e-6 * weight);
}

TEST(Standing, ImuReadsGravityAtRest) {
  EXPECT_NEAR(tenSeconds().imu_specific_force_m_s2 / duet::kGravity, 1.0, 0.01);
}

TEST(Standing, ResultsUnchangedWithATenTimesSmallerStep) {
  StandingParams coarse, fine;
  coarse.duration_s = fine.duration_s = 3.0;
  fine.sim.substeps = 10;
  const StandingResult a = runStanding(model(), coarse), b = runStanding(model(), fine);
  EXPECT_NEAR(a.ankle_fz_sum_N, b.ankle_fz_sum_N, 0.01 * std::abs(b.ankle_fz_sum_N));
  EXPECT_LT((a.base_end_m - b.base_end_m).norm(), 0.05e-3);  // 1% of the 5 mm drift bound
  EXPECT_NEAR(a.imu_specific_force_m_s2, b.imu_specific_force_m_s2, 0.01 * duet::kGravity);
}

// The robot-alone forward dynamics (servoed joints, Newton-Euler for the free base) against
// Simbody's articulated-body solve with the servos as prescribed Motions, away from rest: joint
// commands off the state, joint and base velocities, the base mobilizer's frame turned.
void expectSameAccelerations(const duet::coupling::SimulationParams& p) {
  duet::coupling::CoSimulation sim(model(), p);
  sim.placeStanding(duet::experiments::standingPosture());
  SimTK::State& s = sim.updState();
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = 0.05 * std::sin(1.0 + 3.0 * i);
  std::vector<double> q_c = sim.robot().getJointPositions(s), qdot_c(q_c.size());
  for (std::size_t i = 0; i < q_c.size(); ++i) {
    q_c[i] += 0.02 * std::cos(2.0 * i);
    qdot_c[i] = 0.1 * std::sin(5.0 * i);
  }
  sim.setCommands(q_c, qdot_c);
  sim.system().realize(s, SimTK::Stage::Dynamics);
  const auto& f_u = sim.system().getMobilityForces(s, SimTK::Stage::Dynamics);
  const auto& F_B = sim.system().getRigidBodyForces(s, SimTK::Stage::Dynamics);
  SimTK::Vector udot_aba, udot;
  SimTK::Vector_<SimTK::SpatialVec> A_aba, A;
  sim.matter().calcAccelerationIgnoringConstraints(s, f_u, F_B, udot_aba, A_aba);
  ASSERT_TRUE(sim.robot().isAloneInSystem(s));
  sim.robot().calcAccelerations(s, f_u, F_B, udot, A);
  ASSERT_EQ(udot.size(), udot_aba.size());
  double scale = 0;
  for (int i = 0; i < udot.size(); ++i) scale = std::max(scale, std::abs(udot_aba[i]));
  for (int i = 0; i < udot.size(); ++i) EXPECT_NEAR(udot[i], udot_aba[i], 1e-12 * scale) << "u " << i;
  ASSERT_EQ(A.size(), A_aba.size());
  for (int b = 0; b < A.size(); ++b)
    for (int k = 0; k < 2; ++k) EXPECT_LT((A[b][k] - A_aba[b][k]).norm(), 1e-12 * scale) << "body " << b;
}

TEST(Standing, RobotForwardDynamicsEqualsTheArticulatedBodySolve) {
  duet::coupling::SimulationParams p;
  expectSameAccelerations(p);
  p.X_GB_welded = SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.2,
                                                   SimTK::YAxis, 0.7, SimTK::ZAxis),
                                   SimTK::Vec3(0.1, -0.2, 0.05));
  expectSameAccelerations(p);  // the base's u are in its mobilizer frame F
  p.weld_base = true;
  expectSameAccelerations(p);
}

/// The welded robot at rest with its left elbow commanded 0.1 rad away during the first
/// control period (which advance() has run); dq() is the elbow's motion since.
struct ElbowStep {
  explicit ElbowStep(const duet::coupling::SimulationParams& p) : sim(model(), [&] {
    auto welded = p;
    welded.weld_base = true;
    return welded;
  }()) {
    sim.placeStanding(duet::experiments::standingPosture());
    elbow = sim.robot().jointIndex("arm_left_4_joint");
    q0 = sim.robot().getJointPositions(sim.getState())[elbow];
    std::vector<double> q_c = sim.robot().commands();
    q_c[elbow] += 0.1;
    sim.advance([&](const duet::robot::RobotSensors&) { sim.setCommands(q_c); });
  }
  double dq() const { return sim.robot().getJointPositions(sim.getState())[elbow] - q0; }

  duet::coupling::CoSimulation sim;
  int elbow = -1;
  double q0 = 0;
};

// A command set during a control period acts from the next one, with one substep or ten: the
// welded robot at rest does not move in the period the elbow is commanded 0.1 rad away, and
// does in the next. With the new command acting after the first substep (the old loop) ten
// substeps moved it 5.8e-4 rad in the first period (0.5 w^2 0.1 (1.8 ms)^2).
double elbowAfter(int substeps, int periods) {
  duet::coupling::SimulationParams p;
  p.substeps = substeps;
  ElbowStep step(p);
  for (int k = 1; k < periods; ++k) step.sim.advance();
  return step.dq();
}

TEST(Simulation, NewCommandsActFromTheNextPeriodAtAnySubstepCount) {
  for (int substeps : {1, 10}) EXPECT_NEAR(elbowAfter(substeps, 1), 0.0, 1e-12) << substeps;
  // The next period: the servo's response, 0.5 w^2 0.1 T^2 = 7.2e-4 rad for T = 2 ms
  // (semi-implicit Euler gives twice that in a single step, 1.1 times in ten).
  for (int substeps : {1, 10}) EXPECT_GT(elbowAfter(substeps, 2), 5e-4) << substeps;
}

// SimulationParams::servo reaches the robot's joints: the welded robot's elbow, stepped by
// 0.1 rad from rest, follows the critically damped servo law's closed form for the configured
// bandwidth w, Δq(t) = 0.1 (1 − (1 + w t) e^(−w t)), t from the period the command acts in.
// Ten substeps of 0.2 ms (w dt ≤ 0.012) keep the integration error under 1 % of the step, so
// 2 % tells the bandwidths 20 and 60 rad/s apart (their responses differ by 45 % at t = 1/20 s).
TEST(Simulation, ServoBandwidthIsTheConfiguredOne) {
  for (double w : {20.0, 60.0}) {
    duet::coupling::SimulationParams p;
    p.substeps = 10;
    p.servo.bandwidth_rad_s = w;
    ElbowStep step(p);
    const double t_acts = step.sim.time();
    for (double t : {0.05, 0.1}) {
      while (step.sim.time() - t_acts < t - 1e-9) step.sim.advance();
      const double wt = w * (step.sim.time() - t_acts);
      EXPECT_NEAR(step.dq(), 0.1 * (1 - (1 + wt) * std::exp(-wt)), 2e-3) << "w " << w << " t " << t;
    }
  }
}

TEST(Standing, IsDeterministic) {
  StandingParams p;
  p.duration_s = 1.0;
  const StandingResult a = runStanding(model(), p), b = runStanding(model(), p);
  EXPECT_EQ(a.base_end_m, b.base_end_m);
  EXPECT_EQ(a.ankle_fz_sum_N, b.ankle_fz_sum_N);
}

}  // namespace
