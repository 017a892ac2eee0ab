#pragma once
// A trial's timeseries (docs/outputs.md "timeseries.csv"): one typed record per
// sample, so that a reader names a field (a missing one does not compile) instead of looking a
// column up by its name. The CSV column names live in one table, in timeseries.cpp.

#include <Simbody.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace duet::experiments {

/// SimTK's Vec3 is NaN when default-constructed; a sample's fields start at zero.
inline const SimTK::Vec3 kZero3{0, 0, 0};

/// The robot at one sample. Index 0 of each pair is the left side.
struct RobotSample {
  double t = 0;                              ///< s
  std::array<SimTK::Vec3, 2> hand_B{kZero3, kZero3};  ///< hand link origins, base frame, m
  std::array<SimTK::Vec3, 2> wrist_force_B{kZero3, kZero3};  ///< wrist F/T external force (on the hand), base frame, N
  double torso_yaw = 0, torso_pitch = 0;     ///< encoder angles, rad
  SimTK::Vec2 com{0, 0};                     ///< centre of mass, world x-y, m
  SimTK::Vec2 zmp{0, 0};                     ///< measured ZMP, world x-y, m (NaN: no contact)
  SimTK::Vec2 zmp_ref{0, 0}, com_ref{0, 0};  ///< the walking controller's references, world, m
  std::array<double, 2> sole_fz{0, 0};       ///< ankle F/T normal force, N
  double zmp_margin = 0;  ///< signed distance of the ZMP to the support polygon's edge, m (+ inside)
};

/// The human follower at one sample (world frame).
struct FollowerSample {
  SimTK::Vec2 com{0, 0};                      ///< m
  double pelvis_z = 0;                        ///< m
  std::array<SimTK::Vec3, 2> hand_G{kZero3, kZero3};        ///< contact points, m
  std::array<SimTK::Vec3, 2> hand_force_G{kZero3, kZero3};  ///< force of the robot on each hand, N
  double arm_effort_Nm = 0;   ///< shoulder and elbow torque above gravity compensation (norm)
  double feet_distance_m = 0;  ///< least distance between a follower sole and a robot sole (0: overlap)
  SimTK::Vec2 com_ref{0, 0}, zmp{0, 0};  ///< its balance controller's COM reference and commanded ZMP, m
  /// Its balance controller's divergent component of motion (capture point, Pratt et al. 2006)
  /// as measured and as planned, m: the hands' pull moves the first away from the second.
  SimTK::Vec2 dcm{0, 0}, dcm_ref{0, 0};
};

/// One row of timeseries.csv.
struct Sample {
  RobotSample robot;
  std::optional<FollowerSample> follower;  ///< with a human partner
};

/// The values of `s` in timeseries.csv's column order (the follower's after the robot's).
std::vector<double> calcRow(const Sample& s);
/// Bit for bit equal in every field.
inline bool operator==(const Sample& a, const Sample& b) { return calcRow(a) == calcRow(b); }
inline bool operator!=(const Sample& a, const Sample& b) { return !(a == b); }

/// timeseries.csv: the header (the follower's columns when `with_follower`), then one row per
/// sample, numbers with kCsvDigits significant digits.
std::string formatTimeseriesCsv(const std::vector<Sample>& samples, bool with_follower);

/// One field of every sample, e.g. `column(samples, [](const Sample& s) { return s.robot.t; })`.
template <class Get>
std::vector<double> column(const std::vector<Sample>& samples, Get get) {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const Sample& s : samples) v.push_back(get(s));
  return v;
}

}  // namespace duet::experiments
