#pragma once
// The open position of method.md §2 on the REEM-C: both palms up at waist height in front of
// the pelvis, fingers forward, so the follower's palm-down hands can rest on them. The 16
// upper-body joints are solved by damped least squares on the palm frames (hand_*_palm_link).

#include <Eigen/Geometry>

#include <array>
#include <vector>

#include "duet/robot/robot.h"

namespace duet::robot {

/// Where the palms go in the open position. Keys "posture.<field>"; all lengths in m.
struct OpenPostureParams {
  /// Palm origin above the ground when standing (waist height of the study's open position).
  /// 0.95 m with the 0.80 m walking pelvis puts the palm 0.15 m above the base frame, close
  /// to the REEM-C's relaxed "upper arm down, forearm forward" pose (shoulder centre 0.406 m
  /// and elbow 0.175 m above the base frame at the zero pose; upper arm 0.23 m, forearm
  /// 0.238 m, wrist centre to palm origin 0.067 m; docs/model.md §8). Solved there, the upper
  /// arm is 12 deg from vertical (the least of test_open_posture's 0.60 .. 1.50 m sweep at
  /// hand_forward_m 0.35) and the elbow is bent 81 deg. The sweep reaches 0.85 .. 1.50 m:
  /// lower, the arm would have to stretch beyond its length (0.80 m fails); higher, the upper
  /// arm rises (25 deg at 1.05 m, 44 deg at 1.20 m, above horizontal at 1.45 m).
  double hand_height_m = 0.95;
  double hand_forward_m = 0.35;   ///< palm origin in front of the pelvis (base frame x)
  double hand_lateral_m = 0.23;   ///< |y| of each palm origin (base frame); the shoulder
                                  ///< centres are at |y| = 0.21 m, the elbows at 0.23 m
  double pelvis_height_m = 0.80;  ///< the walking pelvis height (hand height above ground =
                                  ///< pelvis height + base-frame z)

  /// @throws duet::InputError naming the key, e.g. "posture.hand_height_m: nan is not a
  /// finite number", "posture.hand_lateral_m: -0.1 must be >= 0",
  /// "posture.pelvis_height_m: 0 must be > 0".
  void validate() const;
};

/// The palm-frame pose each hand is solved to, base frame (pelvis): 0 = left at
/// (hand_forward_m, +hand_lateral_m, hand_height_m - pelvis_height_m), 1 = right with -y.
/// Orientation (both hands): palm frame x = base +x (fingers forward), palm frame +y (the
/// palm's inside face) = base +z (palm up), palm frame z = base -y; i.e. Rx(+90 deg).
Eigen::Isometry3d openPalmTarget(const OpenPostureParams& p, int side);

/// Arms solved for two palm targets.
struct ArmIkResult {
  std::vector<double> q;              ///< 30 joints, encoder order
  std::array<Eigen::Matrix<double, 6, 1>, 2> error;  ///< final [p - p_d; rotation vector]
  bool converged = false;             ///< both palms within 1 mm and 1 deg
};

/// Damped least squares over the 14 arm joints so each palm frame reaches X_d[side] (base
/// frame), from q_start (30 joints; its legs, torso and head are held), within the URDF limits.
/// @throws std::invalid_argument unless q_start has 30 entries.
ArmIkResult solveArms(const Robot& robot, const std::array<Eigen::Isometry3d, 2>& X_d,
                      const std::vector<double>& q_start);

/// The 30-joint posture (encoder order) with the legs at `legs` (the 12 leg entries copied
/// from q_legs; every other entry of q_legs is ignored) and the 16 upper-body joints solved by
/// damped least squares so each palm frame sits at openPalmTarget(p, side): palms facing up,
/// fingers pointing forward (forearms forward). The torso and head joints are held at 0; only
/// the 14 arm joints move, each kept within its URDF limits. Starts from the elbows at 90 deg
/// (arm_*_4_joint = pi/2), which picks the natural elbow-down branch.
/// Converged means every palm within 1 mm and 1 deg of its target (the solver keeps iterating
/// well below that while the 200 iterations last).
/// @throws duet::InputError from p.validate(), or naming the key whose target the arms cannot
/// reach, e.g. "posture.hand_forward_m: 0.9 m is out of the arms' reach (...)", if the
/// iteration does not converge within 200 iterations.
/// @throws std::invalid_argument unless q_legs has 30 entries with finite leg entries.
std::vector<double> solveOpenPosture(const Robot& robot, const OpenPostureParams& p,
                                     const std::vector<double>& q_legs);

}  // namespace duet::robot
