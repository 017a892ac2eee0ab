#include "duet/robot/open_posture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "duet/input_error.h"
#include "duet/robot/upper_body_task.h"

namespace duet::robot {

namespace {


constexpr int kArmJoints = 7;
constexpr int kMaxIterations = 200;
constexpr double kLambda = 0.05;   ///< DLS damping (m, rad)
constexpr double kMaxStep = 0.2;   ///< largest joint step per iteration (rad)
constexpr double kTolPos = 1e-3;   ///< converged: m
constexpr double kTolRot = 3.14159265358979323846 / 180.0;  ///< converged: rad (1 deg)
/// Iterating stops early once both palms are this close (m, rad): far below the 1 mm / 1 deg
/// acceptance, so left and right come out equally tight (and mirror each other).
constexpr double kTight = 1e-10;
constexpr double kAtLimit = 1e-12;  ///< rad: a joint this close to a bound counts as on it


bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

void OpenPostureParams::validate() const {
  requireFinite("posture.hand_height_m", hand_height_m);
  requireFinite("posture.hand_forward_m", hand_forward_m);
  requireFinite("posture.hand_lateral_m", hand_lateral_m);
  if (hand_lateral_m < 0) failInput("posture.hand_lateral_m", formatNumber(hand_lateral_m) + " must be >= 0");
  requireFinite("posture.pelvis_height_m", pelvis_height_m);
  if (pelvis_height_m <= 0) failInput("posture.pelvis_height_m", formatNumber(pelvis_height_m) + " must be > 0");
}

Eigen::Isometry3d openPalmTarget(const OpenPostureParams& p, int side) {
  // Which palm-frame axis is the palm's inside face (docs/model.md §5, §7)? The fingers run
  // along +x, so the normal is y or z. The palm box is thin along y (-0.0335 .. 0.0224 m, vs
  // z -0.042 .. 0.049 m across the four finger bases at z = r*0.0265 .. -r*0.032), so y is the
  // thickness direction and the normal is +y or -y; z is the across-palm direction, with the
  // thumb at its +r end (tip at z = r*0.090). The inside face is +y:
  //  - the grasping frame, where a grasped object sits, is at (0.13, +0.02, 0): on the +y side;
  //  - the thumb base (y = 0.0134) stands out on +y of the finger bases (y = 0.0042), as a thumb
  //    opposes from the palm side;
  //  - at the zero pose (arms hanging, palm frame x down) the facts put the palm origin at
  //    |y| = 0.23008 and the grasping frame at |y| = 0.21008: +y faces the body midline for
  //    both hands, the palms-to-thighs pose of a hanging arm, and then the right thumb
  //    (+z = x × y = down × left = forward) points forward, as a human's does (and the left
  //    thumb, at -z = -(down × right) = forward, too). -y inside would turn both backward.
  // Palm up with the fingers forward is then, for both hands, x_palm = +x_B, y_palm = +z_B,
  // z_palm = x × y = -y_B: Rx(+90 deg); each thumb points outward (right thumb -y_B, left
  // thumb at -z_palm = +y_B), as on a human's palm-up hands.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(SimTK::Pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.hand_forward_m, side == 0 ? p.hand_lateral_m : -p.hand_lateral_m,
                                    p.hand_height_m - p.pelvis_height_m);
  return X;
}

ArmIkResult solveArms(const Robot& robot, const std::array<Eigen::Isometry3d, 2>& X_d,
                      const std::vector<double>& q_start) {
  const int n = robot.model().numJoints();
  if (int(q_start.size()) != n)
    throw std::invalid_argument("solveArms: q_start must have " + std::to_string(n) + " joints");
  std::vector<double> q = q_start;
  // A kinematic copy with the base welded: the palm poses relative to the pelvis depend on
  // the upper-body joints only.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const Robot kin(robot.sharedModel(), matter, /*weld_base=*/true);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();

  // Each arm's 7 columns of the upper-body vector, with their limits. Torso columns stay 0.
  const auto& names = upperBodyJointNames();
  std::array<std::array<int, kArmJoints>, 2> cols{};
  std::array<int, 2> filled{0, 0};
  UpperBodyVector qub = gatherUpperBody(q), lower, upper;
  for (int c = 0; c < kUpperBodyJoints; ++c) {
    const std::string name = names[std::size_t(c)];
    const JointMobilizer& j = kin.built().joint(name);
    lower[c] = j.lower;
    upper[c] = j.upper;
    const int side = startsWith(name, "arm_left_") ? 0 : startsWith(name, "arm_right_") ? 1 : -1;
    if (side < 0) continue;
    cols[std::size_t(side)][std::size_t(filled[std::size_t(side)]++)] = c;
    qub[c] = std::clamp(qub[c], lower[c], upper[c]);
  }
  if (filled[0] != kArmJoints || filled[1] != kArmJoints)
    throw std::logic_error("solveArms: expected 7 joints per arm");

  std::array<Vector6d, 2> e;
  for (int it = 0;; ++it) {
    scatterUpperBody(qub, q);
    kin.setJointPositions(s, q);  // zero velocities
    system.realize(s, SimTK::Stage::Velocity);
    std::array<HandKinematics, 2> k;
    bool tight = true;
    for (int side = 0; side < 2; ++side) {
      k[std::size_t(side)] = calcHandKinematics(kin, s, side);
      e[std::size_t(side)] = calcPoseError(k[std::size_t(side)].X_BH, X_d[std::size_t(side)]);
      tight = tight && e[std::size_t(side)].head<3>().norm() < kTight &&
              e[std::size_t(side)].tail<3>().norm() < kTight;
    }
    if (tight || it == kMaxIterations) break;

    for (int side = 0; side < 2; ++side) {
      const auto& c = cols[std::size_t(side)];
      Eigen::Matrix<double, 6, kArmJoints> J;
      for (int a = 0; a < kArmJoints; ++a) J.col(a) = k[std::size_t(side)].J.col(c[std::size_t(a)]);
      // dq = J^T (J J^T + lambda^2 I)^-1 (-e), scaled so no joint moves more than kMaxStep.
      // A joint on a limit that the step would push further out is taken out of the solve
      // (its column zeroed) and the step recomputed, so the other joints take over its share.
      std::array<bool, kArmJoints> blocked{};
      Eigen::Matrix<double, kArmJoints, 1> dq;
      for (int pass = 0; pass <= kArmJoints; ++pass) {
        Eigen::Matrix<double, 6, kArmJoints> Jf = J;
        for (int a = 0; a < kArmJoints; ++a)
          if (blocked[std::size_t(a)]) Jf.col(a).setZero();
        const Eigen::Matrix<double, 6, 6> A =
            Jf * Jf.transpose() + kLambda * kLambda * Eigen::Matrix<double, 6, 6>::Identity();
        dq = Jf.transpose() * A.ldlt().solve(-e[std::size_t(side)]);
        const double biggest = dq.cwiseAbs().maxCoeff();
        if (biggest > kMaxStep) dq *= kMaxStep / biggest;
        bool changed = false;
        for (int a = 0; a < kArmJoints; ++a) {
          const int col = c[std::size_t(a)];
          if (blocked[std::size_t(a)]) continue;
          if ((qub[col] - lower[col] <= kAtLimit && dq[a] < 0) ||
              (upper[col] - qub[col] <= kAtLimit && dq[a] > 0)) {
            blocked[std::size_t(a)] = true;
            changed = true;
          }
        }
        if (!changed) break;
      }
      for (int a = 0; a < kArmJoints; ++a) {
        const int col = c[std::size_t(a)];
        qub[col] = std::clamp(qub[col] + dq[a], lower[col], upper[col]);
      }
    }
  }

  scatterUpperBody(qub, q);
  ArmIkResult r{q, e, true};
  for (int side = 0; side < 2; ++side)
    r.converged = r.converged && e[std::size_t(side)].head<3>().norm() <= kTolPos &&
                  e[std::size_t(side)].tail<3>().norm() <= kTolRot;
  return r;
}

std::vector<double> solveOpenPosture(const Robot& robot, const OpenPostureParams& p,
                                     const std::vector<double>& q_legs) {
  p.validate();
  const int n = robot.model().numJoints();
  if (int(q_legs.size()) != n)
    throw std::invalid_argument("solveOpenPosture: q_legs must have " + std::to_string(n) +
                                " joints, got " + std::to_string(q_legs.size()));
  std::vector<double> q(std::size_t(n), 0.0);
  for (const auto& leg : ReemcNames::leg_joints)
    for (const char* name : leg) {
      const int i = robot.jointIndex(name);
      if (!std::isfinite(q_legs[std::size_t(i)]))
        throw std::invalid_argument(std::string("solveOpenPosture: q_legs[") + name + "] = " +
                                    formatNumber(q_legs[std::size_t(i)]) + " is not finite");
      q[std::size_t(i)] = q_legs[std::size_t(i)];
    }

  // Start with the elbows at 90 deg (forearms forward): the natural elbow-down branch.
  for (const char* elbow : {"arm_left_4_joint", "arm_right_4_joint"})
    q[std::size_t(robot.jointIndex(elbow))] = SimTK::Pi / 2;
  const ArmIkResult ik = solveArms(robot, {openPalmTarget(p, 0), openPalmTarget(p, 1)}, q);
  const std::array<Vector6d, 2>& e = ik.error;
  // Accept within 1 mm / 1 deg; otherwise blame the target coordinate the worse palm misses most.
  int worst = -1;
  double worst_score = 1.0;
  for (int side = 0; side < 2; ++side) {
    const double pos = e[std::size_t(side)].head<3>().norm(), rot = e[std::size_t(side)].tail<3>().norm();
    const double score = std::max(pos / kTolPos, rot / kTolRot);
    if (!(score <= worst_score)) {  // also catches nan
      worst = side;
      worst_score = std::isfinite(score) ? score : SimTK::Infinity;
    }
  }
  if (worst >= 0) {
    const Vector6d& ew = e[std::size_t(worst)];
    int axis = 0;
    ew.head<3>().cwiseAbs().maxCoeff(&axis);
    static const char* const key[3] = {"posture.hand_forward_m", "posture.hand_lateral_m",
                                       "posture.hand_height_m"};
    const double value[3] = {p.hand_forward_m, p.hand_lateral_m, p.hand_height_m};
    const bool reached = ew.head<3>().norm() <= kTolPos;
    failInput(key[axis], formatNumber(value[axis]) + " m " +
                        (reached ? "leaves the palms no palm-up, fingers-forward orientation within "
                                   "the arm joint limits"
                                 : "is out of the arms' reach") +
                        " (the " + (worst == 0 ? "left" : "right") + " palm stays " +
                        formatNumber(ew.head<3>().norm()) + " m / " +
                        formatNumber(ew.tail<3>().norm() * 180.0 / SimTK::Pi) + " deg from its target after " +
                        std::to_string(kMaxIterations) + " iterations)");
  }
  return ik.q;
}

}  // namespace duet::robot
