// Sensor emulation: wrist F/T under a known push, F/T computed two ways, IMU conventions.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/constants.h"
#include "duet/coupling/simulation.h"
#include "duet/experiments/standing.h"

#include "support/duet_test_support.h"

namespace {

using duet::coupling::CoSimulation;
using duet::coupling::SimulationParams;
using duet::robot::ReemcNames;
using SimTK::SpatialVec;
using SimTK::Vec3;

const std::shared_ptr<const duet::robot::RobotModel>& model() { return duet::test::reemc(); }

/// The robot hanging from a welded base 1.5 m up (feet clear of the ground), arms bent so the
/// hands sit in front of the robot.
SimulationParams hangingParams() {
  SimulationParams p;
  p.weld_base = true;
  p.X_GB_welded = SimTK::Transform(Vec3(0, 0, 1.5));
  return p;
}

std::vector<double> armsForward() {
  std::vector<double> q = duet::experiments::standingPosture();
  const auto& names = ReemcNames::joints();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string n = names[i];
    if (n == "arm_left_4_joint" || n == "arm_right_4_joint") q[i] = 1.2;  // elbows bent
  }
  return q;
}

duet::robot::RobotSensors settle(CoSimulation& sim, double seconds) {
  duet::robot::RobotSensors last;
  const long ticks = std::lround(seconds / sim.params().control_period_s);
  for (long k = 0; k < ticks; ++k) sim.advance([&](const duet::robot::RobotSensors& s) { last = s; });
  return last;
}

TEST(WristForceTorque, KnownPushShowsUpWithSignAndFrame) {
  for (int side = 0; side < 2; ++side) {
    CoSimulation sim(model(), hangingParams());
    sim.placeStanding(armsForward());
    // 0.13 m along the palm from the palm frame: the hand's grasping point (docs/model.md §5).
    const Vec3 p_palm(0.13, 0.02, 0);
    const Vec3 f_G(12.0, -7.0, 25.0);
    sim.setExternalForce(ReemcNames::hand[side], p_palm, f_G);
    const auto sensors = settle(sim, 2.0);
    sim.system().realize(sim.getState(), SimTK::Stage::Position);
    const SimTK::Transform X_GS =
        sim.robot().findLinkTransformInGround(sim.getState(), ReemcNames::wrist_ft[side]);
    const Vec3 p_G =
        sim.robot().findLinkTransformInGround(sim.getState(), ReemcNames::hand[side]) * p_palm;
    // Expected: the push itself, about the sensor origin, in the sensor frame.
    const Vec3 f_S = ~X_GS.R() * f_G;
    const Vec3 m_S = ~X_GS.R() * ((p_G - X_GS.p()) % f_G);
    const SpatialVec& w = sensors.wrist[side].external_S;
    EXPECT_LT((w[1] - f_S).norm(), 0.01 * f_G.norm()) << "side " << side << " force " << w[1];
    EXPECT_LT((w[0] - m_S).norm(), 0.01 * m_S.norm()) << "side " << side << " moment " << w[0];
    // The other wrist feels nothing but noise from the settling arm.
    EXPECT_LT(sensors.wrist[1 - side].external_S[1].norm(), 0.01 * f_G.norm());
  }
}

TEST(WristForceTorque, RawReadingIsPushPlusTheHandsWeightAtRest) {
  CoSimulation sim(model(), hangingParams());
  sim.placeStanding(armsForward());
  const auto sensors = settle(sim, 2.0);
  sim.system().realize(sim.getState(), SimTK::Stage::Position);
  const auto& st = sim.getState();
  const auto& hand = sim.matter().getMobilizedBody(sim.robot().built().link(ReemcNames::hand[0]).body);
  const double m = hand.getBodyMass(st);
  const SimTK::Transform X_GS = sim.robot().findLinkTransformInGround(st, ReemcNames::wrist_ft[0]);
  const Vec3 weight_S = ~X_GS.R() * Vec3(0, 0, -m * duet::kGravity);
  EXPECT_LT((sensors.wrist[0].raw_S[1] - weight_S).norm(), 1e-3 * m * duet::kGravity);
  EXPECT_LT(sensors.wrist[0].external_S[1].norm(), 1e-3 * m * duet::kGravity);
}

TEST(ForceTorque, NewtonEulerAgreesWithSimbodyReactionsWhileMoving) {
  // Standing, with the arms swinging: inertial terms are large, both computations must agree.
  CoSimulation sim(model());
  sim.placeStanding(duet::experiments::standingPosture());
  std::vector<double> q = duet::experiments::standingPosture();
  const int elbow = 19;  // arm_left_4_joint
  ASSERT_STREQ(ReemcNames::joints()[elbow], "arm_left_4_joint");
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    q[elbow] = 0.8 + 0.6 * std::sin(2 * SimTK::Pi * 2.0 * k * 1e-3);
    sim.advance([&](const duet::robot::RobotSensors& s) {
      // Simbody's own path: realize Acceleration, then its mobilizer reactions.
      sim.system().realize(sim.getState(), SimTK::Stage::Acceleration);
      SimTK::Vector_<SpatialVec> reactions;
      sim.matter().calcMobilizerReactionForces(sim.getState(), reactions);
      for (int side = 0; side < 2; ++side)
        for (const char* joint : {ReemcNames::wrist_joint[side], ReemcNames::ankle_joint[side]}) {
          const bool wrist = joint == ReemcNames::wrist_joint[side];
          const char* frame = wrist ? ReemcNames::wrist_ft[side] : ReemcNames::sole[side];
          const auto& body = sim.matter().getMobilizedBody(sim.robot().built().joint(joint).body);
          const SimTK::Transform X_GS = sim.robot().findLinkTransformInGround(sim.getState(), frame);
          const Vec3 p_GM = body.getBodyTransform(sim.getState()) * body.getOutboardFrame(sim.getState()).p();
          const SpatialVec R = reactions[body.getMobilizedBodyIndex()];
          const SpatialVec raw_G(-(R[0] + (p_GM - X_GS.p()) % R[1]), -R[1]);
          const SpatialVec& raw_S = wrist ? s.wrist[side].raw_S : s.ankle[side].raw_S;
          const SpatialVec ours(X_GS.R() * raw_S[0], X_GS.R() * raw_S[1]);
          worst = std::max(worst, (ours[1] - raw_G[1]).norm() + (ours[0] - raw_G[0]).norm());
        }
    });
    sim.setCommands(q);
  }
  EXPECT_LT(worst, 1e-6);  // N and N m; both are exact Newton-Euler, so only round-off differs
}

TEST(Imu, FlippedFrameReadsMinusGAlongItsZAtRest) {
  // imu_link is rotated 180 deg about x from the base (docs/model.md §5): its z points down, so the
  // specific force (up, +g in the world) reads -g on the IMU's z.
  CoSimulation sim(model());
  sim.placeStanding(duet::experiments::standingPosture());
  const auto sensors = settle(sim, 2.0);
  EXPECT_NEAR(sensors.imu.f_I[2], -duet::kGravity, 0.01 * duet::kGravity);
  EXPECT_LT(std::hypot(sensors.imu.f_I[0], sensors.imu.f_I[1]), 0.01 * duet::kGravity);
  EXPECT_LT(sensors.imu.w_I.norm(), SimTK::convertDegreesToRadians(0.1));  // 0.1 deg/s: at rest
}

}  // namespace
