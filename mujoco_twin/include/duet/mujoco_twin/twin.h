#pragma once
// A MuJoCo twin of duet's coupled standing scene, for `duet bench`: the same Simbody system
// (REEM-C and the follower's body, as duet built them) written as MJCF body by body, so both
// engines integrate the same masses, inertias, joint frames and starting state.
//
// What maps onto what (MuJoCo 2.2.2, Debian's libmujoco-dev):
//  - Pin mobilizer -> hinge at the outboard frame's origin about its z; Free -> freejoint;
//    Weld -> a body without joint. Mass properties copied (COM, central inertia in the body
//    frame). q = 0 is the same pose in both; the state starts at duet's placed state.
//  - Position-servoed joints (the robot's and the follower's legs; duet prescribes
//    udot = w^2 (q_c - q) + 2 zeta w (qdot_c - u), multibody/joint_servo.h) -> position actuators
//    kp = w^2 I, kv = 2 zeta w I, with I the joint's load: the whole subject's inertia about the
//    joint axis at the start pose (the largest inertia the joint can carry, its feet on the
//    floor), so the servo's bandwidth on that load is duet's w; plus an armature of
//    1.25 zeta w h I (0.15 I), which keeps MuJoCo's explicit kv stable on light feet and hands
//    at 2 ms (twin.cpp says why).
//  - The follower's trunk and arm impedance -> joint stiffness k about springref q_ref and
//    damping d (the law's d: MuJoCo's Euler step treats joint damping implicitly, the backward
//    Euler duet's d_step stands for); the shoulder-elbow coupling and the gravity-compensation torque (held at the
//    start's value) as applied generalized forces.
//  - Ground contact boxes -> a small sphere at each of duet's contact corners (the same
//    points) against a plane, friction as duet's; MuJoCo's soft contact with the stiffest
//    reference MuJoCo allows at the step (time constant 2h, critical damping).
//  - The palms (held hands, coupling/hand_contact.h) -> a spring-damper between the human palm
//    point and its rest point on the robot palm plane: duet's normal and tangential stiffness
//    and the damping duet applies, equal and opposite on both bodies, applied each step from
//    that step's kinematics (explicit, as in duet).

#include <memory>
#include <string>
#include <vector>

#include "duet/coupling/simulation.h"

struct mjModel_;
struct mjData_;

namespace duet::mujoco_twin {

struct TwinOptions {
  double step_s = 2e-3;            ///< duet's control period and step
  double sphere_radius_m = 1e-3;   ///< contact spheres at the corners: small against the sole
};

class Twin {
 public:
  /// The twin of `sim`'s system in its current state (realized to Velocity by the caller's
  /// placement). @throws std::runtime_error with MuJoCo's compiler message, or for a mobilizer
  /// kind the twin does not map.
  explicit Twin(const coupling::CoSimulation& sim, TwinOptions o = {});
  ~Twin();
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;

  /// One step of step_s.
  void step();
  double time() const;
  /// The MJCF the twin was compiled from.
  const std::string& mjcf() const { return mjcf_; }
  int numDofs() const;
  double totalMass() const;  ///< kg, every body
  /// Vertical component of every contact's force on the bodies, summed, N (after a step).
  double calcVerticalContactForce() const;
  /// Origin of each free root body in Ground (robot, then follower), m.
  std::vector<SimTK::Vec3> rootPositions() const;
  /// Largest tilt of a free root's z axis from the vertical, rad.
  double maxRootTilt() const;

 private:
  struct Spring;
  struct Coupled;
  void applyForces();

  TwinOptions o_;
  std::string mjcf_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<int> roots_;  ///< MuJoCo body ids of the free roots
  std::vector<Spring> springs_;
  std::vector<Coupled> coupled_;
  std::vector<double> bias_;  ///< constant generalized forces (gravity compensation), by dof
};

/// One timed run.
struct HoldRun {
  double simulated_s = 0, wall_s = 0, real_time_factor = 0;
  /// The same on the process's CPU time: what one core gives, whatever else the host runs.
  double cpu_s = 0, cpu_real_time_factor = 0;
  int dofs = 0;
  double step_s = 0;
};

/// The twin of `sim` held for duration_s.
HoldRun runTwinHold(const coupling::CoSimulation& sim, double duration_s, TwinOptions o = {});
/// Debian's libmujoco-samples humanoid.xml as found at configure time, else "".
std::string humanoidPath();
/// MuJoCo's own 27-DOF humanoid (its timestep, zero controls, from its initial pose) for
/// duration_s: the machine's calibration. @throws std::runtime_error when it cannot be loaded.
HoldRun runHumanoid(double duration_s, const std::string& path = humanoidPath());
/// The CPU model from /proc/cpuinfo, or "unknown".
std::string cpuModel();

}  // namespace duet::mujoco_twin
