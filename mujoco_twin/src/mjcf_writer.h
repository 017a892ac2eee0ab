#pragma once
// MJCF text for a CoSimulation's Simbody system (twin.h says what maps onto what).

#include <string>
#include <vector>

#include "duet/mujoco_twin/twin.h"

namespace duet::mujoco_twin::detail {

/// Body i of the Simbody tree is MJCF body "b<i>", its joint "j<i>", a servo's actuator "a<i>".
std::string bodyName(int mobilized_body);
std::string jointName(int mobilized_body);

/// A position-servoed joint: its body and gains.
struct Servo {
  int body;
  multibody::ServoParams gains;
};
/// The robot's joints (all servoed; CoSimulation builds the robot with the default gains) and
/// the follower's leg joints.
std::vector<Servo> findServos(const coupling::CoSimulation& sim);

/// The model: bodies and joints of every mobilized body, contact spheres at the ground
/// contact's corners, joint stiffness and damping of the follower's impedance, one position
/// actuator (gains 1, set once the model is compiled) per servoed joint.
/// @throws std::runtime_error for a mobilizer other than Pin, Free or Weld.
std::string writeMjcf(const coupling::CoSimulation& sim, const TwinOptions& o);

}  // namespace duet::mujoco_twin::detail
