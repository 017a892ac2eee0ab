#pragma once
// duet's REEM-C: the model (const, shared by runs) and its assembly into a Simbody system
// with position-servoed joints and the robot's sensors.

#include <Simbody.h>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "duet/multibody/builder.h"
#include "duet/multibody/joint_servo.h"
#include "duet/multibody/kinematics.h"
#include "duet/multibody/sensors.h"
#include "duet/multibody/urdf_model.h"

namespace duet::robot {

// The multibody vocabulary Robot's API speaks (built(), the servo gains).
using multibody::BuiltMultibody;
using multibody::JointMobilizer;
using multibody::LinkFrame;
using multibody::ServoParams;

/// "paper": the study's 76 kg (the URDF's torso_payload_link kept); "urdf": the 68.63 kg of
/// the description's inertials (that link excluded).
enum class MassModel { Paper, Urdf };
/// @throws duet::InputError for anything but "paper" or "urdf".
MassModel parseMassModel(const std::string& name);

/// Path of duet's REEM-C URDF: $DUET_MODEL_DIR/reemc.urdf when set, else the source tree's,
/// else the installed copy.
std::string defaultRobotUrdf();

/// Names of the REEM-C frames and joints duet relies on (one place for them).
struct ReemcNames {
  static const std::array<const char*, 30>& joints();  ///< encoder/command order
  static constexpr const char* base = "base_link";
  static constexpr const char* imu = "imu_link";
  static constexpr const char* payload = "torso_payload_link";
  /// The torso's yaw joint (turns the upper body; the TR cue).
  static constexpr const char* torso_yaw_joint = "torso_1_joint";
  static constexpr const char* sole[2] = {"left_sole_link", "right_sole_link"};
  static constexpr const char* wrist_ft[2] = {"wrist_left_ft_link", "wrist_right_ft_link"};
  static constexpr const char* hand[2] = {"hand_left_palm_link", "hand_right_palm_link"};
  /// Joints whose mobilizer carries each sensor's wrench (as Gazebo's F/T plugin does).
  static constexpr const char* ankle_joint[2] = {"leg_left_6_joint", "leg_right_6_joint"};
  static constexpr const char* wrist_joint[2] = {"arm_left_7_joint", "arm_right_7_joint"};
  /// Held fixed in the study (method.md §1): welded at 0 in the simulation.
  static constexpr const char* head_joints[2] = {"head_1_joint", "head_2_joint"};
  /// Each leg hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll (left, right).
  static constexpr const char* leg_joints[2][6] = {
      {"leg_left_1_joint", "leg_left_2_joint", "leg_left_3_joint", "leg_left_4_joint",
       "leg_left_5_joint", "leg_left_6_joint"},
      {"leg_right_1_joint", "leg_right_2_joint", "leg_right_3_joint", "leg_right_4_joint",
       "leg_right_5_joint", "leg_right_6_joint"}};
};

/// The loaded robot description: immutable, cheap to share between runs.
class RobotModel {
 public:
  /// @throws duet::InputError for a bad file or a model lacking a REEM-C frame or joint.
  static std::shared_ptr<const RobotModel> load(const std::string& urdf_path,
                                                MassModel mass_model = MassModel::Paper);
  const multibody::UrdfModel& urdf() const { return urdf_; }
  MassModel massModel() const { return mass_model_; }
  multibody::BuildOptions buildOptions() const;
  int numJoints() const { return int(ReemcNames::joints().size()); }

 private:
  multibody::UrdfModel urdf_;
  MassModel mass_model_ = MassModel::Paper;
};

/// The robot's sensor set, read once per control tick (sim.control_period_s). Index 0 = left,
/// 1 = right.
struct RobotSensors {
  double t = 0;                   ///< s
  std::vector<double> q, qdot;    ///< encoders, rad and rad/s, encoder order
  multibody::ImuReading imu;
  multibody::ForceTorqueReading ankle[2];    ///< in the sole frames
  multibody::ForceTorqueReading wrist[2];    ///< in the wrist F/T frames
};

/// REEM-C added to a Simbody system. Keeps the name maps, the joint commands and the sensors.
/// Owns no Simbody objects (the system does); must outlive the system's use.
class Robot {
 public:
  /// Adds bodies, servos and decorations to `matter`. With `weld_base` the base is welded to
  /// Ground at X_GB; otherwise it gets a Free mobilizer whose q = 0 pose is X_GB.
  Robot(std::shared_ptr<const RobotModel> model, SimTK::SimbodyMatterSubsystem& matter,
        bool weld_base = false, const SimTK::Transform& X_GB = SimTK::Transform(),
        ServoParams servo = {});

  const RobotModel& model() const { return *model_; }
  const std::shared_ptr<const RobotModel>& sharedModel() const { return model_; }
  /// Encoder index of a joint. @throws duet::InputError for an unknown name.
  int jointIndex(const std::string& name) const;
  const BuiltMultibody& built() const { return built_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const SimTK::MobilizedBody& body(const std::string& link) const;
  /// Pose of a URDF link frame in Ground (Position stage).
  SimTK::Transform findLinkTransformInGround(const SimTK::State& s, const std::string& link) const;

  /// The robot's own centre of mass and its velocity, Ground (Position / Velocity stage);
  /// other bodies in the system (a partner) do not count.
  SimTK::Vec3 calcCenterOfMass(const SimTK::State& s) const;
  SimTK::Vec3 calcCenterOfMassVelocity(const SimTK::State& s) const;
  /// Joint positions (rad), encoder order, from the state.
  std::vector<double> getJointPositions(const SimTK::State& s) const;
  /// Sets joint positions and zero joint velocities in the state (initial conditions).
  void setJointPositions(SimTK::State& s, const std::vector<double>& q) const;
  /// Position commands (rad) and optional velocity feed-forward (rad/s), encoder order.
  /// Invalidates the state's Dynamics stage. @throws std::invalid_argument on a size mismatch.
  void setCommands(SimTK::State& s, const std::vector<double>& q_c,
                   const std::vector<double>& qdot_c = {}) const;
  const std::vector<double>& commands() const { return commands_->q; }
  const std::vector<double>& commandVelocities() const { return commands_->qdot; }

  /// Reads all sensors. Requires the Dynamics stage and the bodies' spatial accelerations
  /// A_GB (one per body, Ground; e.g. from SimbodyMatterSubsystem::calcAccelerationIgnoringConstraints).
  RobotSensors readSensors(const SimTK::State& s, const SimTK::Vector_<SimTK::SpatialVec>& A_GB) const;
  /// The joint servos' gains (bandwidth, damping ratio), as built.
  const ServoParams& servo() const { return servo_; }
  /// Forward dynamics of the robot's own tree. Every servoed joint's acceleration is its servo
  /// law (as its prescribed Motion gives it), so
  /// only the free base's six are unknown: the body accelerations are computed with the base's
  /// at zero, then the base's follows from Newton-Euler for the whole robot (its momentum rate
  /// equals the applied forces) with its spatial inertia about the base origin. The same
  /// equations as SimbodyMatterSubsystem::calcAccelerationIgnoringConstraints (equal to rounding,
  /// ~1e-15) at about a third of its cost on Debian's Simbody. Outputs udot and the bodies'
  /// spatial accelerations A_GB (Ground). Dynamics stage; `mobilityForces` and `bodyForces` are
  /// the system's applied forces. Other trees in the system (the follower) are not solved: their
  /// udot entries are zero and their A_GB the accelerations that gives; solve them separately
  /// (their mass matrix is a block of its own: no constraint joins the trees).
  void calcAccelerations(const SimTK::State& s, const SimTK::Vector& mobilityForces,
                         const SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector& udot,
                         SimTK::Vector_<SimTK::SpatialVec>& A_GB) const;
  /// True when the system's mobilities are the robot's alone (calcAccelerations then solves all).
  bool isAloneInSystem(const SimTK::State& s) const;

  /// The servo torques (N m) the commanded motion needs, encoder order, by inverse dynamics
  /// with the applied forces of the state and the accelerations udot (Dynamics stage).
  std::vector<double> calcServoTorques(const SimTK::State& s, const SimTK::Vector& udot) const;

 private:
  struct Commands {
    std::vector<double> q, qdot;
  };
  multibody::ForceTorqueSensor makeForceTorque(const char* joint, const char* frame) const;
  struct Slot {
    int q, u;  ///< the joint's entries in the state's q and u; -1 for a locked joint
  };
  const std::vector<Slot>& jointSlots(const SimTK::State& s) const;
  const SimTK::MultibodySystem& system() const;

  std::shared_ptr<const RobotModel> model_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  ServoParams servo_;
  bool weld_base_ = false;
  SimTK::Rotation R_GF_;  ///< the free base's mobilizer frame F in Ground (its u are in F)
  BuiltMultibody built_;
  std::shared_ptr<Commands> commands_;
  std::vector<SimTK::MobilizedBodyIndex> joint_bodies_;  ///< encoder order
  std::vector<double> lower_, upper_;                     ///< position limits, encoder order
  std::vector<SimTK::MobilizedBodyIndex> bodies_;        ///< the robot's bodies
  mutable std::vector<Slot> joint_slots_;                 ///< filled on first use
  struct BodyMass {  ///< a robot body's mass properties (Instance stage), for calcAccelerations
    SimTK::MobilizedBodyIndex index;
    const SimTK::MobilizedBody* body;
    double m;
    SimTK::Vec3 p_BC;    ///< mass centre in the body frame
    SimTK::Mat33 I_C_B;  ///< central inertia in the body frame
  };
  mutable std::vector<BodyMass> body_mass_;               ///< filled on first use
  /// udot with every servoed joint at its servo law and the base's six at zero.
  void fillServoAccelerations(const SimTK::State& s, SimTK::Vector& udot) const;
  const std::vector<BodyMass>& bodyMasses(const SimTK::State& s) const;  ///< filled on first use
  mutable std::vector<SimTK::Vec3> origins_;              ///< calcAccelerations' work buffer
  mutable std::vector<multibody::BodyMassPoint> mass_points_;  ///< bodies_'s, filled on first use
  const std::vector<multibody::BodyMassPoint>& massPoints(const SimTK::State& s) const;
  mutable std::optional<bool> alone_;                     ///< isAloneInSystem, found on first use
  multibody::ImuSensor imu_;
  std::array<multibody::ForceTorqueSensor, 2> ankle_, wrist_;
};

}  // namespace duet::robot

namespace duet::robot {

/// What `duet model --json` reports, at the zero pose with the base frame at the origin.
struct ModelSummary {
  double total_mass_kg = 0;
  SimTK::Vec3 com_zero_pose_m{0};             ///< base frame
  std::vector<JointMobilizer> joints;         ///< encoder order
  std::map<std::string, SimTK::Vec3> frames;  ///< left/right_sole, left/right_wrist_ft, base frame
};
ModelSummary calcModelSummary(std::shared_ptr<const RobotModel> model);

}  // namespace duet::robot
