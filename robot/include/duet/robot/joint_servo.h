#pragma once
// A one-degree-of-freedom mobilizer driven as a position servo (ServoParams in robot.h): its
// acceleration is prescribed, udot = w^2 (q_c - q) + 2 zeta w (qdot_c - u). Used for REEM-C's
// joints and for the follower's legs.

#include <Simbody.h>

#include <memory>
#include <vector>

#include "duet/robot/robot.h"

namespace duet::robot {

/// The servo law: the joint acceleration for the command (q_c, qdot_c) at the joint state (q, u).
/// One definition, used by the Motion below and by Robot::calcAccelerations, so both give the
/// same bits.
inline double servoAcceleration(const ServoParams& p, double q_c, double qdot_c, double q, double u) {
  const double w = p.bandwidth_rad_s;
  return w * w * (q_c - q) + 2 * p.damping_ratio * w * (qdot_c - u);
}

/// Adds the servo as a Motion on `body`'s mobilizer, reading its command at `index` of the
/// shared command vectors (which must outlive the system).
void addJointServo(SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex body,
                   std::shared_ptr<const std::vector<double>> q_c,
                   std::shared_ptr<const std::vector<double>> qdot_c, int index, ServoParams p);

}  // namespace duet::robot
