#pragma once
// The assembled co-simulation: one Simbody system holding the robot, gravity and the ground
// contact, advanced by a fixed-step semi-implicit Euler loop that stops once per control
// period to read the sensors and accept new joint commands.

#include <Simbody.h>

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "duet/coupling/ground_contact.h"
#include "duet/coupling/human_partner.h"
#include "duet/robot/robot.h"

namespace duet::coupling {

struct SimulationParams {
  double control_period_s = 2e-3;   ///< 500 Hz control and integration step (docs/parameters.md)
  int substeps = 1;                 ///< integration steps per control period
  multibody::ServoParams servo;
  GroundContactParams ground;
  bool weld_base = false;           ///< base welded to Ground (tests, fixed-base use)
  SimTK::Transform X_GB_welded;     ///< the welded base's pose in Ground
  std::optional<PartnerParams> partner;  ///< the human follower, holding the robot's hands
};

/// The state stopped being finite: thrown by CoSimulation::advance, which checks every q and u
/// once per control period. what() is one line naming the time and the coordinate, e.g.
/// "simulation diverged at t = 1.234 s: robot joint 'arm_left_2_joint' u is not finite".
class SimulationDiverged : public std::runtime_error {
 public:
  SimulationDiverged(double t, const std::string& coordinate);
  double time() const { return t_; }  ///< s, the end of the control period that diverged
  const std::string& coordinate() const { return coordinate_; }

 private:
  double t_;
  std::string coordinate_;
};

/// Test-only fault injection (docs/reliability.md): when the environment variable
/// DUET_TEST_FAULT_NAN_AT_S holds a time T (s), the first control period that ends at or after T
/// sets the velocity u of the robot's first moving, unlocked joint to NaN, so that tests see advance() report a
/// divergence. Read once per CoSimulation; never set it outside tests.
inline constexpr const char* kFaultNanEnv = "DUET_TEST_FAULT_NAN_AT_S";

class CoSimulation {
 public:
  /// @throws duet::InputError when the robot model has no "sole_contact" collision boxes.
  CoSimulation(std::shared_ptr<const robot::RobotModel> model, SimulationParams params = {});
  CoSimulation(const CoSimulation&) = delete;
  CoSimulation& operator=(const CoSimulation&) = delete;

  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& updForces() { return forces_; }
  const SimTK::State& getState() const { return state_; }
  SimTK::State& updState() { return state_; }
  const robot::Robot& robot() const { return *robot_; }
  /// The follower, or null without a partner.
  const HumanPartner* partner() const { return partner_.get(); }
  HumanPartner* updPartner() { return partner_.get(); }
  const GroundContact& ground() const { return *ground_; }
  /// Index of the contact box under each sole (0 left, 1 right) in ground().
  int soleBox(int side) const { return sole_box_[side]; }
  const SimulationParams& params() const { return params_; }
  double time() const { return state_.getTime(); }
  double integrationStep() const { return params_.control_period_s / params_.substeps; }

  /// Sets the joints to q (encoder order) with zero velocity, commands q, and places the base
  /// at (x, y) so that both soles rest on the ground at their static penetration; then the
  /// partner, if any, in the open position facing the robot.
  void placeStanding(const std::vector<double>& q, double x = 0, double y = 0);

  /// Advances one control period. `controller` receives the sensors read at the period's
  /// start and may call setCommands(); new commands act from the next period (one-sample
  /// delay, as in a sampled servo loop), whatever the substeps. The partner's controller runs
  /// after it, with the same delay. @throws SimulationDiverged when a q or u is no longer
  /// finite at the period's end.
  using Controller = std::function<void(const robot::RobotSensors&)>;
  void advance(const Controller& controller = {});
  /// Sets (replaces) a constant external force, N in Ground, at point p_L (m, in the frame
  /// of URDF link `link`) on the robot: pushes, pulls, disturbances. @throws InputError for an
  /// unknown link.
  void setExternalForce(const std::string& link, const SimTK::Vec3& p_L, const SimTK::Vec3& f_G);
  void clearExternalForces();
  /// Generalized accelerations and body spatial accelerations (Ground) of the last dynamics
  /// evaluation, i.e. at the start of the current control period while a Controller runs.
  const SimTK::Vector& getUDot() const { return udot_; }
  const SimTK::Vector_<SimTK::SpatialVec>& getBodyAccelerations() const { return A_GB_; }
  /// The forward dynamics advance() integrates, on a state `s` of this system with its Dynamics
  /// stage realized: generalized accelerations udot and body spatial accelerations A_GB
  /// (Ground), resized to the system. Solved tree by tree (robot, follower), which equals
  /// Simbody's articulated-body solve of the whole system to round-off.
  void calcAccelerations(const SimTK::State& s, SimTK::Vector& udot,
                         SimTK::Vector_<SimTK::SpatialVec>& A_GB) const;
  /// Joint commands for the robot (see robot::Robot::setCommands).
  void setCommands(const std::vector<double>& q_c, const std::vector<double>& qdot_c = {});

 private:
  void evaluate();
  void integrate(const SimTK::Vector& udot);
  /// @throws SimulationDiverged naming the first non-finite q (else u) in the state.
  void checkFinite() const;
  /// "robot joint 'NAME'", "follower base 'NAME'", ...: who owns the body's mobilizer.
  std::string describeBody(SimTK::MobilizedBodyIndex b) const;
  /// The robot's and the partner's commands in force, and their exchange with held_ (advance()
  /// holds a period's new commands until its end when it has substeps).
  struct HeldCommands {
    std::vector<double> q, qdot;
    HumanPartner::Commands partner;
  };
  HeldCommands captureCommands() const;
  void exchangeHeldCommands();

  SimulationParams params_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::unique_ptr<robot::Robot> robot_;
  GroundContact* ground_ = nullptr;  ///< owned by its Force::Custom
  class ExternalForces;
  ExternalForces* external_ = nullptr;  ///< owned by its Force::Custom
  std::unique_ptr<HumanPartner> partner_;
  std::vector<int> free_quaternions_;    ///< first q of each Free mobilizer (w, x, y, z)
  int sole_box_[2] = {-1, -1};
  SimTK::State state_;
  SimTK::Vector udot_, qdot_, u_next_;
  SimTK::Vector_<SimTK::SpatialVec> A_GB_;
  HeldCommands held_;
  double fault_nan_at_s_ = SimTK::NaN;  ///< kFaultNanEnv's time, NaN when unset
};

}  // namespace duet::coupling
