#pragma once
// The upper-body controller on the robot: the hands as it sees them (pose, twist and Jacobian of
// each palm frame relative to the base frame, wrist F/T wrenches moved to the palm) and the
// per-control-tick task that feeds method.md §3's laws and writes the 16 joint commands.

#include <Eigen/Geometry>
#include <Simbody.h>

#include <array>

#include "duet/robot/robot.h"
#include "duet/robot/upper_body.h"

namespace duet::robot {

struct HandKinematics {
  Eigen::Isometry3d X_BH = Eigen::Isometry3d::Identity();  ///< palm frame in the base frame
  HandJacobian J = HandJacobian::Zero();  ///< base frame, rows [linear; angular], 16 columns
  Vector6d V_BH = Vector6d::Zero();       ///< J qdot: [v (m/s); w (rad/s)] relative to the base
};

/// The 16 upper-body joints' mobilizers as seen from hand `side`, fixed with the topology:
/// found once for the per-tick form of calcHandKinematics (each handle and name look-up costs).
struct HandChain {
  int side = 0;
  struct Joint {
    const SimTK::MobilizedBody* mobod;
    int u;              ///< its mobility in the state
    bool on_path;       ///< between the palm and Ground (else its Jacobian column is zero)
    SimTK::Transform X_BM;  ///< its outboard frame
  };
  std::array<Joint, kUpperBodyJoints> joints;
};
/// Take it once the system's topology is complete (handles move while bodies are added).
HandChain findHandChain(const Robot& robot, const SimTK::State& s, int side);

/// Hand `side` (0 left, 1 right) at the state's joint positions and velocities (Velocity
/// stage). The base's own motion does not enter: everything is relative to the pelvis.
HandKinematics calcHandKinematics(const Robot& robot, const SimTK::State& s, int side);
/// The same with the chain found once: the same arithmetic, the same numbers to the last bit.
HandKinematics calcHandKinematics(const Robot& robot, const SimTK::State& s, const HandChain& chain);

/// Pose error X - X_d as the controller uses it: [p - p_d; rotation vector of R R_d^T].
Vector6d calcPoseError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_d);

/// The wrench the partner exerts on hand `side`, [f; m about the palm origin], base frame,
/// from that wrist's F/T reading (Position stage).
Vector6d calcHandWrench(const Robot& robot, const SimTK::State& s, const RobotSensors& sensors,
                        int side);

/// Targets and cues for one tick, in the base frame.
struct UpperBodyTargets {
  std::array<Eigen::Isometry3d, 2> X_d{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  std::array<Vector6d, 2> F_app{Vector6d::Zero(), Vector6d::Zero()};  ///< HW cue
  UpperBodyVector q_d = UpperBodyVector::Zero();                      ///< rad
};

/// How fast the commanded targets move at one instant (base frame).
struct UpperBodyTargetRates {
  std::array<Vector6d, 2> V_d{Vector6d::Zero(), Vector6d::Zero()};  ///< [v (m/s); w (rad/s)]
  UpperBodyVector qdot_d = UpperBodyVector::Zero();                  ///< rad/s
};

/// method.md §3's "no step changes" applied to the targets: when new targets are asked for at
/// t0 (a cue's onset or end), the commanded targets move from where they are at t0 to the new
/// ones along transitionFraction(t - t0, t_t) (upper_body.h), the law the gains follow: hand
/// positions, applied wrenches and q_d linearly in s, hand orientations by slerp with s. A
/// change during a transition restarts it from the commanded value at that time (continuous
/// in value); asking for the current goal again leaves the transition running.
class TargetRamp {
 public:
  /// Settled at `targets`. transition_s (s): t_t, 0 makes every change a step.
  /// @throws duet::InputError if it is negative or not finite ("controller.transition_s: ...").
  TargetRamp(const UpperBodyTargets& targets, double transition_s);
  /// Asks for `goal` from time t (s); see the class comment.
  void setGoal(const UpperBodyTargets& goal, double t);
  const UpperBodyTargets& goal() const { return goal_; }
  /// The commanded targets at time t (s); the goal exactly once the transition is over.
  UpperBodyTargets commanded(double t) const;
  /// d/dt of commanded(t): the hand twists (rotation about a fixed base-frame axis) and dq_d/dt.
  UpperBodyTargetRates rates(double t) const;
  double transitionStart() const { return t0_; }  ///< t0 of the latest change (s)

 private:
  UpperBodyTargets start_, goal_;
  double t0_ = 0;
  double transition_s_;
  /// Rotation vector (base frame) of R_goal R_start^T per hand: the slerp's axis times angle.
  std::array<Eigen::Vector3d, 2> rotation_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

/// The discrete first-order low-pass y += a (x - y), a = 1 - exp(-2 pi f_c T): the exact
/// response of 1 / (1 + s / (2 pi f_c)) to an input held over each period T (s). f_c = 0 passes
/// x through. The first call returns x (no start-up transient).
class WrenchLowPass {
 public:
  WrenchLowPass(double cutoff_hz, double period_s);
  const Vector6d& filter(const Vector6d& x);

 private:
  double a_;
  Vector6d y_ = Vector6d::Zero();
  bool started_ = false;
};

/// Runs the UpperBodyController every control tick on the robot's sensors: the wrist wrenches
/// at the palms, low-passed (UpperBodyParams::ft_lowpass_hz), their untared force deciding
/// contact, then tared (F_m). The laws and the position errors use the commanded targets,
/// which move to newly set targets over UpperBodyParams::transition_s (TargetRamp).
class UpperBodyTask {
 public:
  /// Starts from the state's joint positions (commands = positions) with the hands' current
  /// poses as targets. `control_period_s` (s): the period at which update() is called, the
  /// controller's integration step (SimulationParams::control_period_s).
  UpperBodyTask(const Robot& robot, UpperBodyParams params, const SimTK::State& s,
                double control_period_s);
  /// One tick: writes the 16 upper-body commands (and their velocities) into q_c, qdot_c
  /// (encoder order). `s` must be realized to Velocity.
  void update(const SimTK::State& s, const RobotSensors& sensors, std::vector<double>& q_c,
              std::vector<double>& qdot_c);
  /// The targets asked for (the goal of the commanded ones). A change made through this
  /// reference is picked up at the next update(), whose time starts the transition.
  UpperBodyTargets& updTargets() { return targets_; }
  const UpperBodyTargets& getTargets() const { return targets_; }
  /// Asks for `targets` from time t (s): the commanded targets move to them over t_t from t.
  void setTargets(const UpperBodyTargets& targets, double t);
  /// The targets the latest tick used (moving from the old to the new over t_t).
  const UpperBodyTargets& commandedTargets() const { return commanded_; }
  const UpperBodyController& controller() const { return controller_; }
  /// Hand position error norms |p - p_d| (m) at the latest tick, left and right, against the
  /// commanded targets: a target change is not read as a deflection.
  const std::array<double, 2>& positionErrors() const { return position_error_; }
  /// The wrist F/T bias taken off the readings (base frame, [f; m] at the palm), zero until
  /// the tare time (UpperBodyParams::ft_tare_time_s).
  const std::array<Vector6d, 2>& wrenchBias() const { return bias_; }

 private:
  const Robot& robot_;
  UpperBodyController controller_;
  UpperBodyTargets targets_;    ///< asked for
  TargetRamp ramp_;             ///< moves the commanded targets to targets_
  UpperBodyTargets commanded_;  ///< at the latest tick
  std::array<double, 2> position_error_{0, 0};
  std::array<WrenchLowPass, 2> lowpass_;
  std::array<HandChain, 2> chains_;
  /// Called with the raw hand wrenches each tick: accumulates the tare window, then subtracts.
  void tare(double t, std::array<Vector6d, 2>& F_m);
  std::array<Vector6d, 2> bias_{Vector6d::Zero(), Vector6d::Zero()};
  std::array<Vector6d, 2> bias_sum_{Vector6d::Zero(), Vector6d::Zero()};
  int bias_samples_ = 0;
  bool tared_ = false;
};

}  // namespace duet::robot
