#include "duet/robot/sensors.h"

namespace duet::robot {

using SimTK::SpatialVec;
using SimTK::Vec3;

namespace {

/// Moves a wrench [torque; force] from point `from` to point `to` (both in Ground).
SpatialVec shiftWrench(const SpatialVec& w, const Vec3& from, const Vec3& to) {
  return SpatialVec(w[0] + (from - to) % w[1], w[1]);
}

SpatialVec reexpress(const SimTK::Rotation& R_SG, const SpatialVec& w) {
  return SpatialVec(R_SG * w[0], R_SG * w[1]);
}

}  // namespace

ForceTorqueReading readForceTorque(const SimTK::SimbodyMatterSubsystem& matter,
                                   const SimTK::State& s, const ForceTorqueSensor& sensor,
                                   const SimTK::Vector_<SpatialVec>& reactions, const Vec3& g_G) {
  const SimTK::MobilizedBody& body = matter.getMobilizedBody(sensor.distal);
  const SimTK::Transform& X_GB = body.getBodyTransform(s);
  const SimTK::Transform X_GS = X_GB * sensor.X_BS;
  const Vec3 p_GM = X_GB * body.getOutboardFrame(s).p();
  // Reaction of the parent on the distal body at M; the distal part exerts its negative.
  const SpatialVec raw_G = -shiftWrench(reactions[sensor.distal], p_GM, X_GS.p());

  // Newton-Euler of the distal body: external = momentum rate - weight + raw.
  const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
  const double m = mp.getMass();
  const Vec3 p_GC = X_GB * mp.getMassCenter();
  const Vec3 a_GC = body.findStationAccelerationInGround(s, mp.getMassCenter());
  const Vec3 w = body.getBodyAngularVelocity(s);
  const Vec3 alpha = body.getBodyAngularAcceleration(s);
  const SimTK::Inertia I_C_G = mp.calcCentralInertia().reexpress(~X_GB.R());
  const SpatialVec momentum_rate_C(I_C_G * alpha + w % (I_C_G * w), m * a_GC);
  const SpatialVec weight_C(Vec3(0), m * g_G);
  const SpatialVec external_G =
      shiftWrench(momentum_rate_C - weight_C, p_GC, X_GS.p()) + raw_G;

  const SimTK::Rotation R_SG = ~X_GS.R();
  return ForceTorqueReading{reexpress(R_SG, external_G), reexpress(R_SG, raw_G)};
}

ImuReading readImu(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                   const ImuSensor& imu, const Vec3& g_G) {
  const SimTK::MobilizedBody& body = matter.getMobilizedBody(imu.body);
  const SimTK::Rotation R_GI = body.getBodyRotation(s) * imu.X_BI.R();
  const Vec3 a_G = body.findStationAccelerationInGround(s, imu.X_BI.p());
  ImuReading r;
  r.R_WI = R_GI;
  r.w_I = ~R_GI * body.getBodyAngularVelocity(s);
  r.f_I = ~R_GI * (a_G - g_G);
  return r;
}

}  // namespace duet::robot
