// duet's REEM-C against the published numbers of docs/model.md (§1, §4, §5, §8).
#include <gtest/gtest.h>

#include <cmath>

#include "duet/robot/robot.h"

namespace {

using duet::robot::MassModel;
using duet::robot::ReemcNames;
using duet::robot::RobotModel;
using SimTK::Vec3;

struct ZeroPose {
  explicit ZeroPose(MassModel mass)
      : model(RobotModel::load(duet::robot::defaultRobotUrdf(), mass)),
        matter(system),
        robot(model, matter, /*weld_base=*/true) {
    system.realizeTopology();
    state = system.getDefaultState();
    system.realize(state, SimTK::Stage::Position);
  }
  Vec3 origin(const std::string& link) const {
    return robot.findLinkTransformInGround(state, link).p();
  }
  std::shared_ptr<const RobotModel> model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  duet::robot::Robot robot;
  SimTK::State state;
};

TEST(ModelFacts, ThirtyRevoluteJointsWithLimits) {
  const auto model = RobotModel::load(duet::robot::defaultRobotUrdf());
  int revolute = 0;
  for (const auto& j : model->urdf().joints())
    if (j.kind == duet::multibody::JointKind::Revolute) {
      ++revolute;
      EXPECT_LT(j.lower, j.upper) << j.name;
      EXPECT_GT(j.velocity, 0) << j.name;
      EXPECT_GT(j.effort, 0) << j.name;
    }
  EXPECT_EQ(revolute, 30);
  // docs/model.md §2 spot checks: knee 0..150 deg, 138.3 N m, 3.225 rad/s.
  const auto& knee = model->urdf().joints();
  for (const auto& j : knee)
    if (j.name == "leg_left_4_joint") {
      EXPECT_NEAR(j.upper, 2.617994, 1e-6);
      EXPECT_DOUBLE_EQ(j.effort, 138.3);
      EXPECT_DOUBLE_EQ(j.velocity, 3.225);
    }
}

TEST(ModelFacts, MassModels) {
  // The study's 76 kg; the description's inertials sum to 68.62625 kg (docs/model.md §4).
  EXPECT_NEAR(ZeroPose(MassModel::Paper).matter.calcSystemMass(ZeroPose(MassModel::Paper).state),
              76.0, 1e-9);
  ZeroPose urdf(MassModel::Urdf);
  EXPECT_NEAR(urdf.matter.calcSystemMass(urdf.state), 68.62625, 1e-9);
}

TEST(ModelFacts, ZeroPoseComWithUrdfMasses) {
  ZeroPose z(MassModel::Urdf);
  const Vec3 com = z.matter.calcSystemMassCenterLocationInGround(z.state);
  // docs/model.md §4: (-0.0021, -0.0009, -0.0218) m in base_link; 5 mm tolerance (issue acceptance).
  EXPECT_LT((com - Vec3(-0.0021, -0.0009, -0.0218)).norm(), 5e-3);
  const double sole_z = z.origin("left_sole_link")[2];
  EXPECT_NEAR(com[2] - sole_z, 0.839, 5e-3);
}

TEST(ModelFacts, ZeroPoseFramePositions) {
  ZeroPose z(MassModel::Paper);
  // docs/model.md §1 (joint positions, world at zero pose) and §5 (sensor frames); 1 mm tolerance.
  const std::vector<std::pair<std::string, Vec3>> expected = {
      {"left_sole_link", {0, 0.075, -0.86053}},        {"right_sole_link", {0, -0.075, -0.86053}},
      {"wrist_left_ft_link", {0, 0.23008, -0.11634}},  {"wrist_right_ft_link", {0, -0.23008, -0.11634}},
      {"leg_left_1_link", {0, 0.075, -0.14353}},       {"leg_right_1_link", {0, -0.075, -0.14353}},
      {"leg_left_3_link", {0, 0.075, -0.14353}},       {"leg_right_3_link", {0, -0.075, -0.14353}},
      {"leg_left_4_link", {0, 0.075, -0.44353}},       {"leg_right_4_link", {0, -0.075, -0.44353}},
      {"leg_left_5_link", {0, 0.075, -0.74353}},       {"leg_right_5_link", {0, -0.075, -0.74353}},
      {"leg_left_6_link", {0, 0.075, -0.74353}},       {"leg_right_6_link", {0, -0.075, -0.74353}},
      {"arm_left_1_link", {0, 0, 0.4618}},             {"arm_right_1_link", {0, 0, 0.4618}},
      {"arm_left_2_link", {0, 0.21008, 0.40551}},      {"arm_right_2_link", {0, -0.21008, 0.40551}},
      {"imu_link", {0, 0, 0}},
  };
  for (const auto& [link, p] : expected)
    EXPECT_LT((z.origin(link) - p).norm(), 1e-3) << link << " at " << z.origin(link);
  // Sole frames keep the base axes at the zero pose (docs/model.md §5).
  const SimTK::Rotation R = z.robot.findLinkTransformInGround(z.state, "left_sole_link").R();
  EXPECT_LT(std::abs(R.convertRotationToAngleAxis()[0]), 1e-9);  // no rotation
}

TEST(ModelFacts, ModelSummaryMatchesTheAssembly) {
  const auto summary = duet::robot::calcModelSummary(
      RobotModel::load(duet::robot::defaultRobotUrdf(), MassModel::Urdf));
  EXPECT_NEAR(summary.total_mass_kg, 68.62625, 1e-9);
  EXPECT_EQ(summary.joints.size(), 30u);
  EXPECT_LT((summary.frames.at("right_wrist_ft") - Vec3(0, -0.23008, -0.11634)).norm(), 1e-3);
}

}  // namespace

namespace {

TEST(ModelFacts, HeadJointsAreWeldedInTheAssembly) {
  // The study holds the head fixed: the assembly welds head_1/2 at 0. Mass and zero-pose COM
  // must equal those of the unlocked tree.
  ZeroPose welded(duet::robot::MassModel::Paper);
  EXPECT_EQ(welded.matter.getNumMobilities(), 28);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  duet::multibody::BuildOptions options;
  options.weld_root = true;
  duet::multibody::buildMultibody(welded.model->urdf(), matter, options);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  system.realize(s, SimTK::Stage::Position);
  EXPECT_EQ(matter.getNumMobilities(), 30);
  EXPECT_NEAR(matter.calcSystemMass(s), welded.matter.calcSystemMass(welded.state), 1e-12);
  EXPECT_LT((matter.calcSystemMassCenterLocationInGround(s) -
             welded.matter.calcSystemMassCenterLocationInGround(welded.state)).norm(), 1e-12);
  const auto q = welded.robot.getJointPositions(welded.state);
  EXPECT_EQ(q[welded.robot.jointIndex("head_1_joint")], 0.0);
  EXPECT_TRUE(welded.robot.built().joint("head_2_joint").locked);
}

}  // namespace
