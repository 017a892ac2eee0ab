// The open position (method.md §2): palms up, fingers forward, at the requested points in front
// of the pelvis, solved by DLS over the arm joints; checked with Simbody's own forward
// kinematics of a fresh copy of the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "duet/input_error.h"
#include "duet/robot/open_posture.h"

namespace {

using namespace duet::robot;

/// The robot with its base welded at the origin, so Ground = the base frame.
struct Fixture {
  Fixture() : model(RobotModel::load(defaultRobotUrdf())), matter(system), robot(model, matter, true) {
    system.realizeTopology();
    s = system.getDefaultState();
  }
  /// The standing legs (knees bent) every test starts from.
  std::vector<double> legs() const {
    std::vector<double> q(30, 0.0);
    for (int side = 0; side < 2; ++side) {
      q[std::size_t(robot.jointIndex(ReemcNames::leg_joints[side][2]))] = -0.3;
      q[std::size_t(robot.jointIndex(ReemcNames::leg_joints[side][3]))] = 0.6;
      q[std::size_t(robot.jointIndex(ReemcNames::leg_joints[side][4]))] = -0.3;
    }
    return q;
  }
  SimTK::Transform link(const std::vector<double>& q, const std::string& name) {
    robot.setJointPositions(s, q);
    system.realize(s, SimTK::Stage::Position);
    return robot.findLinkTransformInGround(s, name);
  }
  std::shared_ptr<const RobotModel> model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  Robot robot;
  SimTK::State s;
};

double deg(double rad) { return rad * 180.0 / SimTK::Pi; }

void printPosture(const Robot& robot, const std::vector<double>& q, const char* title) {
  std::cout << title << " (deg):\n";
  for (const char* side : {"left", "right"}) {
    std::cout << "  arm_" << side << "_1..7:";
    for (int j = 1; j <= 7; ++j) {
      char buf[16];
      std::snprintf(buf, sizeof buf, " %7.2f",
                    deg(q[std::size_t(robot.jointIndex("arm_" + std::string(side) + "_" +
                                                       std::to_string(j) + "_joint"))]));
      std::cout << buf;
    }
    std::cout << "\n";
  }
}

/// Both palms at their targets (position, orientation), palms up, fingers forward, checked
/// with forward kinematics; the grasping frame (the palm's inside) above the palm origin.
void expectOpenPosture(Fixture& f, const OpenPostureParams& p, const std::vector<double>& q) {
  for (int side = 0; side < 2; ++side) {
    SCOPED_TRACE(side == 0 ? "left" : "right");
    const SimTK::Transform X = f.link(q, ReemcNames::hand[side]);
    const Eigen::Isometry3d X_d = openPalmTarget(p, side);
    const SimTK::Vec3 p_d(X_d.translation().x(), X_d.translation().y(), X_d.translation().z());
    EXPECT_LT((X.p() - p_d).norm(), 1e-3) << "palm at " << X.p() << ", target " << p_d;
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = X.R()[i][j];
    const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(R * X_d.linear().transpose())).angle();
    EXPECT_LT(std::abs(deg(angle)), 1.0);
    const SimTK::Vec3 normal = X.R() * SimTK::Vec3(0, 1, 0), fingers = X.R() * SimTK::Vec3(1, 0, 0);
    EXPECT_GT(SimTK::dot(normal, SimTK::Vec3(0, 0, 1)), 0.999) << "palm normal " << normal;
    EXPECT_GT(SimTK::dot(fingers, SimTK::Vec3(1, 0, 0)), 0.999) << "fingers " << fingers;
    // The thumb (palm z = r*0.090, r = +1 right) points outward: right -y, left +y.
    const SimTK::Vec3 thumb = X.R() * SimTK::Vec3(0, 0, side == 0 ? -1.0 : 1.0);
    EXPECT_GT(thumb[1] * (side == 0 ? 1.0 : -1.0), 0.999) << "thumb " << thumb;
    const std::string grasp = std::string("hand_") + (side == 0 ? "left" : "right") + "_grasping_frame";
    EXPECT_NEAR(f.link(q, grasp).p()[2] - X.p()[2], 0.02, 1e-3);  // the palm's inside faces up
    // Natural branch: the elbow below the shoulder, behind the palm.
    const std::string arm = std::string("arm_") + (side == 0 ? "left" : "right");
    const SimTK::Vec3 shoulder = f.link(q, arm + "_2_link").p(), elbow = f.link(q, arm + "_4_link").p();
    EXPECT_LT(elbow[2], shoulder[2]);
    EXPECT_LT(elbow[0], X.p()[0]);
  }
}

void expectWithinLimits(const Robot& robot, const std::vector<double>& q) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    const JointMobilizer& j = robot.built().joint(ReemcNames::joints()[i]);
    EXPECT_GE(q[i], j.lower) << j.name;
    EXPECT_LE(q[i], j.upper) << j.name;
  }
}

TEST(OpenPosture, DefaultsPutThePalmsUpAtTheTargets) {
  Fixture f;
  const OpenPostureParams p;
  const std::vector<double> legs = f.legs();
  const std::vector<double> q = solveOpenPosture(f.robot, p, legs);
  printPosture(f.robot, q, "open posture, defaults");
  ASSERT_EQ(q.size(), 30u);
  expectOpenPosture(f, p, q);
  expectWithinLimits(f.robot, q);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::string name = ReemcNames::joints()[i];
    if (name.rfind("leg_", 0) == 0) {
      EXPECT_EQ(q[i], legs[i]) << name;  // legs copied
    } else if (name.rfind("arm_", 0) != 0) {
      EXPECT_EQ(q[i], 0.0) << name;  // torso, head at 0
    }
  }
}

TEST(OpenPosture, LeftAndRightMirrorEachOther) {
  Fixture f;
  const std::vector<double> q = solveOpenPosture(f.robot, OpenPostureParams{}, f.legs());
  const SimTK::Vec3 l = f.link(q, ReemcNames::hand[0]).p(), r = f.link(q, ReemcNames::hand[1]).p();
  EXPECT_LT((l - SimTK::Vec3(r[0], -r[1], r[2])).norm(), 1e-3) << l << " vs " << r;
  // The joint angles mirror too: each left-arm axis is the right one's mirror image as a
  // rotation axis, (x, y, z) -> (-x, y, -z) (docs/model.md §1), so mirrored postures have equal angles.
  for (int j = 1; j <= 7; ++j) {
    const std::string n = "_" + std::to_string(j) + "_joint";
    EXPECT_NEAR(q[std::size_t(f.robot.jointIndex("arm_left" + n))],
                q[std::size_t(f.robot.jointIndex("arm_right" + n))], 1e-4)
        << "arm_*" << n;
  }
}

TEST(OpenPosture, OtherHeightsAndDistancesConverge) {
  Fixture f;
  for (const auto& [height, forward] : {std::pair{1.05, 0.30}, std::pair{0.90, 0.40}}) {
    SCOPED_TRACE("height " + std::to_string(height) + " forward " + std::to_string(forward));
    OpenPostureParams p;
    p.hand_height_m = height;
    p.hand_forward_m = forward;
    const std::vector<double> q = solveOpenPosture(f.robot, p, f.legs());
    printPosture(f.robot, q, ("open posture, height " + std::to_string(height) + " m, forward " +
                              std::to_string(forward) + " m").c_str());
    expectOpenPosture(f, p, q);
    expectWithinLimits(f.robot, q);
  }
}

TEST(OpenPosture, ReachSweepAtTheDefaultForwardDistance) {
  // Informational (documents the choice of hand_height_m): which heights the solver reaches,
  // and how far the upper arm leaves vertical and the elbow bends there.
  Fixture f;
  int reached_near_default = 0;
  for (int cm = 60; cm <= 150; cm += 5) {
    OpenPostureParams p;
    p.hand_height_m = cm / 100.0;
    try {
      const std::vector<double> q = solveOpenPosture(f.robot, p, f.legs());
      const SimTK::Vec3 sh = f.link(q, "arm_left_2_link").p(), el = f.link(q, "arm_left_4_link").p();
      const SimTK::Vec3 up = el - sh;
      std::printf("  height %.2f m: reached; upper arm %5.1f deg from vertical, elbow %5.1f deg\n",
                  p.hand_height_m, deg(std::acos(-up[2] / up.norm())),
                  deg(q[std::size_t(f.robot.jointIndex("arm_left_4_joint"))]));
      if (cm >= 85 && cm <= 105) ++reached_near_default;
    } catch (const duet::InputError& e) {
      std::printf("  height %.2f m: %s\n", p.hand_height_m, e.what());
    }
  }
  EXPECT_EQ(reached_near_default, 5);
}

TEST(OpenPosture, UnreachableTargetThrowsNamingTheKey) {
  Fixture f;
  OpenPostureParams p;
  p.hand_forward_m = 0.9;
  try {
    solveOpenPosture(f.robot, p, f.legs());
    FAIL() << "expected duet::InputError";
  } catch (const duet::InputError& e) {
    const std::string what = e.what();
    std::cout << "error: " << what << "\n";
    EXPECT_EQ(what.rfind("posture.hand_forward_m: 0.9 m is out of the arms' reach", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

TEST(OpenPosture, BadParametersThrowNamingTheKey) {
  Fixture f;
  auto message = [&](OpenPostureParams p) {
    try {
      solveOpenPosture(f.robot, p, f.legs());
    } catch (const duet::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  OpenPostureParams p;
  p.hand_height_m = std::nan("");
  EXPECT_EQ(message(p).rfind("posture.hand_height_m: nan is not a finite number", 0), 0u) << message(p);
  p = {};
  p.hand_lateral_m = -0.1;
  EXPECT_EQ(message(p).rfind("posture.hand_lateral_m:", 0), 0u) << message(p);
  p = {};
  p.pelvis_height_m = 0;
  EXPECT_EQ(message(p).rfind("posture.pelvis_height_m:", 0), 0u) << message(p);
  p = {};
  p.hand_height_m = 2.2;  // far above the shoulders
  EXPECT_EQ(message(p).rfind("posture.hand_height_m: 2.2 m is out of the arms' reach", 0), 0u)
      << message(p);
  EXPECT_THROW(solveOpenPosture(f.robot, OpenPostureParams{}, std::vector<double>(12, 0.0)),
               std::invalid_argument);
}

}  // namespace
