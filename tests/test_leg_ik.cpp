// Analytic leg IK against Simbody's forward kinematics of the same model (two ways).
#include <gtest/gtest.h>

#include <random>

#include "duet/robot/walking.h"

namespace {

using namespace duet::robot;

Eigen::Isometry3d toEigen(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = X.R()[i][j];
    out.translation()[i] = X.p()[i];
  }
  return out;
}

TEST(LegIk, RoundTripThroughSimbodyForwardKinematics) {
  auto model = RobotModel::load(defaultRobotUrdf());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const Robot robot(model, matter, /*weld_base=*/true,
                    SimTK::Transform(SimTK::Rotation(0.1, SimTK::ZAxis), SimTK::Vec3(0.1, -0.05, 0.8)));
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  const LegGeometry leg = LegGeometry::fromRobot(robot);
  EXPECT_NEAR(leg.thigh_m, 0.3, 1e-9);  // docs/model.md §8
  EXPECT_NEAR(leg.shank_m, 0.3, 1e-9);
  EXPECT_NEAR(leg.ankle_height_m, 0.117, 1e-9);

  const auto& names = ReemcNames::leg_joints;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_p = 0, worst_R = 0;
  for (int trial = 0; trial < 50; ++trial) {
    // A reachable configuration: moderate angles, knee bent.
    std::vector<double> q(30, 0.0);
    for (int side = 0; side < 2; ++side) {
      const double vals[6] = {0.3 * u(rng), 0.2 * u(rng), -0.4 + 0.4 * u(rng),
                              0.8 + 0.5 * u(rng), -0.4 + 0.3 * u(rng), 0.15 * u(rng)};
      for (int j = 0; j < 6; ++j) q[robot.jointIndex(names[side][j])] = vals[j];
    }
    robot.setJointPositions(s, q);
    system.realize(s, SimTK::Stage::Position);
    const Eigen::Isometry3d X_WB = toEigen(robot.findLinkTransformInGround(s, ReemcNames::base));
    for (int side = 0; side < 2; ++side) {
      const Eigen::Isometry3d X_WS = toEigen(robot.findLinkTransformInGround(s, ReemcNames::sole[side]));
      Eigen::Matrix<double, 6, 1> q_ik;
      ASSERT_TRUE(solveLegIk(leg, side, X_WB, X_WS, q_ik));
      for (int j = 0; j < 6; ++j) {
        // The solution is unique for a bent knee within these ranges: angles must match.
        EXPECT_NEAR(q_ik[j], q[robot.jointIndex(names[side][j])], 1e-9) << "joint " << names[side][j];
      }
      // And the IK solution reproduces the pose through Simbody's kinematics.
      std::vector<double> q2 = q;
      for (int j = 0; j < 6; ++j) q2[robot.jointIndex(names[side][j])] = q_ik[j];
      SimTK::State s2 = s;
      robot.setJointPositions(s2, q2);
      system.realize(s2, SimTK::Stage::Position);
      const Eigen::Isometry3d X2 = toEigen(robot.findLinkTransformInGround(s2, ReemcNames::sole[side]));
      worst_p = std::max(worst_p, (X2.translation() - X_WS.translation()).norm());
      worst_R = std::max(worst_R, (X2.linear() - X_WS.linear()).norm());
    }
  }
  EXPECT_LT(worst_p, 1e-9);  // m; both are exact kinematics, only round-off differs
  EXPECT_LT(worst_R, 1e-9);
}

TEST(LegIk, OutOfReachIsReported) {
  auto model = RobotModel::load(defaultRobotUrdf());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const Robot robot(model, matter, true);
  const LegGeometry leg = LegGeometry::fromRobot(robot);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity(), X_WS = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, 1.0);  // hip 0.857 m above the sole: leg is 0.717
  X_WS.translation() = Eigen::Vector3d(0, 0.075, 0);
  Eigen::Matrix<double, 6, 1> q;
  EXPECT_FALSE(solveLegIk(leg, 0, X_WB, X_WS, q));
  EXPECT_NEAR(q[3], 0.0, 1e-12);  // straightened toward the target
}

}  // namespace
