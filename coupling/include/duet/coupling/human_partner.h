#pragma once
// The follower in the co-simulation: duet's human body (human/body.h) added to the robot's
// Simbody system, its feet on the same ground contact, its palms on the robot's through
// HandContact, its legs position-servoed to the follower's balance controller, its trunk and
// arms driven by joint impedance torques with gravity compensation, and the controller
// (human/follower.h) fed with what its senses can reach.

#include <Simbody.h>

#include <array>
#include <memory>
#include <vector>

#include "duet/coupling/ground_contact.h"
#include "duet/coupling/hand_contact.h"
#include "duet/human/body.h"
#include "duet/human/follower.h"
#include "duet/multibody/articulated_tree.h"
#include "duet/multibody/builder.h"
#include "duet/multibody/kinematics.h"
#include "duet/robot/robot.h"

namespace duet::coupling {

struct PartnerParams {
  human::HumanParams body;
  human::FollowerParams follower;
  HandContactParams hands;
  /// The follower's soles on the ground: the robot's law with less normal and tangential
  /// damping, since the lighter body chattered at 500 Hz with the robot's (docs/parameters.md).
  GroundContactParams feet_ground{5e5, 5e3, 1e5, 200, 0.8};
  multibody::ServoParams leg_servo;      ///< the reduced lower body's joint servos
  double distance_m = 0.70;          ///< pelvis to pelvis along x at the start (box_step.md);
                                     ///< closer if the arms cannot reach from there
  double hand_press_m = 0.003;       ///< arm setpoint below the robot palm: the hands rest on it
  unsigned seed = 1;
  std::vector<human::PatternStep> pattern;  ///< the steps the follower knows (box step)
  // Per-participant variation and ablations, applied on top of `follower`.
  double arm_stiffness_scale = 1;    ///< scales every trunk and arm stiffness and damping
  double reaction_time_scale = 1;    ///< scales every channel's reaction delay
  /// Sensory channels in use (off: the ablations). Haptic is the hands' spacing; the
  /// hand-force channel also needs follower.perception.force.enabled (off by default).
  bool haptic = true, visual = true, audio = true;
  /// Dance experience 1..5 sets the familiarity with the pattern, (level - 1) / 4 (the
  /// protocol's pattern knowledge); 0 leaves follower.perception.familiarity0.
  int dance_experience = 0;
};

/// The box step as the follower must dance it (box_step.md's follower table), from the
/// robot's table: the opposite foot, the same world displacement.
std::vector<human::PatternStep> followerBoxStep();

class HumanPartner {
 public:
  /// Adds the body, servos, impedance torques, foot boxes and hand contacts (before the
  /// system's topology is realized). @throws duet::InputError for bad body parameters.
  HumanPartner(PartnerParams p, SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
               GroundContact& ground, const robot::Robot& robot);

  /// Puts the follower in the open position facing the robot (which must already be placed),
  /// feet on the ground, and starts its controller. control_period_s (s): the step for which
  /// the joint and palm damping are made stable (useStepDamping). It is the control period,
  /// not the integration step, so that substeps integrate the same model more finely.
  void place(SimTK::State& s, double control_period_s);
  /// One control tick (after the period's dynamics evaluation): senses, decides, commands.
  void tick(SimTK::State& s, double dt);
  /// What tick() commands: the leg servos' targets (rad, rad/s, by joint) and the trunk and arm
  /// gravity compensation (N m), as a value, so CoSimulation can hold them over a period.
  struct Commands {
    std::vector<double> q_c, qdot_c, tau_g;
  };
  Commands getCommands() const;
  void setCommands(SimTK::State& s, const Commands& c);
  void hear(const human::SpeechCue& c) { follower_->hear(c); }

  const human::HumanBody& body() const { return body_; }
  const multibody::BuiltMultibody& built() const { return built_; }
  const human::Follower& follower() const { return *follower_; }
  SimTK::MobilizedBodyIndex root() const { return built_.root; }
  /// Hand contacts: 0 the follower's left hand (on the robot's right), 1 its right.
  std::array<HandContact::Reading, 2> calcHandReadings(const SimTK::State& s) const;
  /// Whole-body COM of the follower, Ground (Position stage).
  SimTK::Vec3 calcCom(const SimTK::State& s) const;
  /// Pose of a body segment's frame in Ground ("pelvis", "left_hand", ...).
  SimTK::Transform findSegmentTransform(const SimTK::State& s, const std::string& segment) const;
  /// Ground contact boxes of the feet (0 left, 1 right).
  int soleBox(int side) const { return sole_box_[side]; }
  /// The trunk and arm impedance torques of the last evaluation, N m, by revolute joint
  /// (0 for leg joints); and the gravity-compensation part of them.
  const std::vector<double>& jointTorques() const;
  const std::vector<double>& gravityTorques() const;
  /// One trunk or arm joint's impedance as applied: tau = k (q_ref - q) - d_step u
  /// + k_c (q_ref_c - q_c) - d_c u_c + tau_bias (the share of gravity compensation), clamped to
  /// +-tau_max; d is the law's damping, d_step what the explicit step applies (useStepDamping).
  struct JointImpedance {
    SimTK::MobilizedBodyIndex body;
    double k = 0, d = 0, d_step = 0, q_ref = 0, tau_bias = 0, tau_max = 0;
    int coupled = -1;  ///< index into jointImpedances() of the coupled joint, or -1
    double k_c = 0, d_c = 0;
  };
  std::vector<JointImpedance> jointImpedances() const;
  /// The bodies of the position-servoed leg joints, and their servo gains.
  std::vector<SimTK::MobilizedBodyIndex> servoedJointBodies() const;
  /// The follower's tree alone (its forward dynamics and J^T), made on first use from `s`
  /// (Model stage or later), its servoed legs prescribed.
  const multibody::ArticulatedTree& tree(const SimTK::State& s) const;
  const multibody::ServoParams& legServo() const { return p_.leg_servo; }
  /// Writes each servoed leg joint's udot entry: its servo law, as its prescribed Motion gives
  /// it (the other entries are left as they are). Position and velocity of the state.
  void fillServoAccelerations(const SimTK::State& s, SimTK::Vector& udot) const;
  const HandContact& hands() const { return *hands_; }
  /// Events since the last call (decisions, commits, lift-offs, landings, reviews).
  std::vector<human::FollowerEvent> takeEvents();
  /// The trial's end at t (s): the events since the last takeEvents() and then the follower's
  /// last ones (Follower::finish: the review of its last step), in time order.
  std::vector<human::FollowerEvent> finish(double t);
  double mass() const { return built_.mass; }
  /// Pelvis-to-pelvis distance the follower started at (place()): PartnerParams::distance_m,
  /// or closer when the robot's hands were out of reach from there.
  double startDistance() const { return distance_m_; }

 private:
  class Impedance;
  human::WorldCues senseRobot(const SimTK::State& s) const;
  void updateGravityCompensation(const SimTK::State& s);
  Eigen::VectorXd getJointPositions(const SimTK::State& s) const;
  // place()'s steps.
  /// Leg angles (rad, by revolute joint; 0 elsewhere) putting each ankle under its hip on the
  /// ground with the pelvis at X_WP. @throws duet::InputError when the legs cannot reach.
  Eigen::VectorXd solveLegPosture(const Eigen::Isometry3d& X_WP) const;
  /// Arm angles (rad) with the pelvis at X_WP: into q each palm on the robot's palm facing it,
  /// palm down, fingers towards the robot, the trunk upright; into q_ref the same hand_press_m
  /// deeper, the impedance's setpoint, so the hands rest on the robot's with its force.
  /// Returns the worst IK position error (m).
  double solveArmPosture(const SimTK::State& s, const Eigen::Isometry3d& X_WP, Eigen::VectorXd& q,
                         Eigen::VectorXd& q_ref) const;
  /// Sets the joints (q, at rest), servo commands and impedance setpoints (q_ref), and the
  /// pelvis at X_WP lowered until the soles rest at their static depth; damping for the step.
  void setStartState(SimTK::State& s, const Eigen::VectorXd& q, const Eigen::VectorXd& q_ref,
                     Eigen::Isometry3d X_WP, double control_period_s);
  /// Starts the follower's controller from the placed state, its COM height the balance's.
  void startFollower(const SimTK::State& s, const Eigen::VectorXd& q_ref);

  PartnerParams p_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  const robot::Robot& robot_;
  GroundContact& ground_;
  human::HumanBody body_;
  multibody::BuiltMultibody built_;
  std::vector<std::string> joints_;              ///< revolute joints, follower order
  std::vector<SimTK::MobilizedBodyIndex> joint_body_;
  std::shared_ptr<std::vector<double>> q_c_, qdot_c_;  ///< leg servo commands (all joints)
  struct ServoSlot {
    int joint, q, u;  ///< index into joints_, and the joint's q and u in the state
  };
  mutable std::vector<ServoSlot> servo_slots_;  ///< fillServoAccelerations', filled on first use
  mutable std::vector<multibody::BodyMassPoint> mass_points_;  ///< bodies_'s, for calcCom
  Impedance* impedance_ = nullptr;               ///< owned by its Force::Custom
  HandContact* hands_ = nullptr;                 ///< owned by its Force::Custom
  std::array<SimTK::Vec3, 2> palm_point_H_;      ///< on each human hand body
  std::array<int, 2> sole_box_{-1, -1};
  double distance_m_ = 0;
  std::vector<SimTK::MobilizedBodyIndex> bodies_;  ///< the follower's bodies
  std::unique_ptr<human::Follower> follower_;
  std::vector<human::FollowerEvent> events_;
  SimTK::Vector_<SimTK::SpatialVec> gravity_forces_;  ///< scratch for updateGravityCompensation
  struct BodyMass {  ///< a follower body's handle and mass properties, read once
    SimTK::MobilizedBodyIndex index;
    const SimTK::MobilizedBody* body;
    double m;
    SimTK::Vec3 p_BC;
  };
  std::vector<BodyMass> body_mass_;           ///< filled on first use
  mutable std::vector<int> joint_q_;          ///< joints' q slots, follower order; on first use
  SimTK::Vector gravity_generalized_;
  mutable std::unique_ptr<multibody::ArticulatedTree> tree_;  ///< tree()'s, made on first use
};

}  // namespace duet::coupling
