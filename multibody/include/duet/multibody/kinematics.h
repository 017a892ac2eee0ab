#pragma once
// Whole-body kinematic quantities of a set of bodies inside a larger Simbody system (the
// robot, or the follower, without the other): mass centre and its velocity, and the tilt of a
// body from the vertical. Ground frame G (z up), SI units.

#include <Simbody.h>

#include <vector>

namespace duet::multibody {

/// Mass centre p_GC of `bodies` (their masses from the state), m, Ground. Position stage.
SimTK::Vec3 calcMassCenter(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                           const std::vector<SimTK::MobilizedBodyIndex>& bodies);
/// Its velocity v_GC, m/s, Ground. Velocity stage.
SimTK::Vec3 calcMassCenterVelocity(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                   const std::vector<SimTK::MobilizedBodyIndex>& bodies);

/// One body's handle and mass properties, found once for the per-tick forms below (Debian's
/// Simbody pays a checked cache look-up for each handle and mass property).
struct BodyMassPoint {
  const SimTK::MobilizedBody* body;
  double m;           ///< kg
  SimTK::Vec3 p_BC;   ///< mass centre, body frame, m
};
/// The bodies' handles and mass properties: take them once the system's topology is complete
/// (handles move while bodies are added) and at the Instance stage or later.
std::vector<BodyMassPoint> findBodyMassPoints(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                              const std::vector<SimTK::MobilizedBodyIndex>& bodies);
/// calcMassCenter and calcMassCenterVelocity on found bodies: the same arithmetic, so the same
/// numbers to the last bit.
SimTK::Vec3 calcMassCenter(const SimTK::State& s, const std::vector<BodyMassPoint>& bodies);
SimTK::Vec3 calcMassCenterVelocity(const SimTK::State& s, const std::vector<BodyMassPoint>& bodies);

}  // namespace duet::multibody
