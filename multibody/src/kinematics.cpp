#include "duet/multibody/kinematics.h"

namespace duet::multibody {

namespace {

/// Mass-weighted mean of a station quantity of each body's mass centre.
template <class Station>
SimTK::Vec3 massWeighted(const std::vector<BodyMassPoint>& bodies, Station station) {
  SimTK::Vec3 sum(0);
  double m = 0;
  for (const BodyMassPoint& b : bodies) {
    sum += b.m * station(*b.body, b.p_BC);
    m += b.m;
  }
  return sum / m;
}

}  // namespace

std::vector<BodyMassPoint> findBodyMassPoints(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                              const std::vector<SimTK::MobilizedBodyIndex>& bodies) {
  std::vector<BodyMassPoint> out;
  out.reserve(bodies.size());
  for (SimTK::MobilizedBodyIndex b : bodies) {
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(b);
    const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
    out.push_back(BodyMassPoint{&body, mp.getMass(), mp.getMassCenter()});
  }
  return out;
}

SimTK::Vec3 calcMassCenter(const SimTK::State& s, const std::vector<BodyMassPoint>& bodies) {
  return massWeighted(bodies, [&](const SimTK::MobilizedBody& b, const SimTK::Vec3& p) {
    return b.findStationLocationInGround(s, p);
  });
}

SimTK::Vec3 calcMassCenterVelocity(const SimTK::State& s, const std::vector<BodyMassPoint>& bodies) {
  return massWeighted(bodies, [&](const SimTK::MobilizedBody& b, const SimTK::Vec3& p) {
    return b.findStationVelocityInGround(s, p);
  });
}

SimTK::Vec3 calcMassCenter(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                           const std::vector<SimTK::MobilizedBodyIndex>& bodies) {
  return calcMassCenter(s, findBodyMassPoints(matter, s, bodies));
}

SimTK::Vec3 calcMassCenterVelocity(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                   const std::vector<SimTK::MobilizedBodyIndex>& bodies) {
  return calcMassCenterVelocity(s, findBodyMassPoints(matter, s, bodies));
}

}  // namespace duet::multibody
