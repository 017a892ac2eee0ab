// The robot standing on the compliant ground for 10 s (issue acceptance), its convergence in
// the integration step, and determinism.
#include <gtest/gtest.h>

#include "duet/constants.h"
#include "duet/experiments/standing.h"

namespace {

using duet::experiments::runStanding;
using duet::experiments::StandingParams;
using duet::experiments::StandingResult;

std::shared_ptr<const duet::robot::RobotModel> model() {
  static auto m = duet::robot::RobotModel::load(duet::robot::defaultRobotUrdf());
  return m;
}

const StandingResult& tenSeconds() {
  static const StandingResult r = runStanding(model());
  return r;
}

TEST(Standing, HoldsTheStandingPostureForTenSeconds) {
  const StandingResult& r = tenSeconds();
  EXPECT_NEAR(r.duration_s, 10.0, 1e-9);
  EXPECT_LE(r.base_drift_m, 5e-3);  // issue bound
  EXPECT_LT(r.max_trunk_tilt_rad, 0.01);
  EXPECT_LT(r.max_servo_torque_ratio, 1.0);  // every servo within its URDF effort limit
}

TEST(Standing, AnkleSensorsCarryTheWeight) {
  const StandingResult& r = tenSeconds();
  const double weight = r.mass_kg * duet::kGravity;
  EXPECT_NEAR(r.ankle_fz_sum_N / weight, 1.0, 0.01);  // issue: within 1%
  // The same force from the contact model itself: the sensor emulation must agree closely.
  EXPECT_NEAR(r.ankle_fz_sum_N, r.contact_fz_sum_N, 1e-6 * weight);
}

TEST(Standing, ImuReadsGravityAtRest) {
  EXPECT_NEAR(tenSeconds().imu_specific_force_m_s2 / duet::kGravity, 1.0, 0.01);
}

TEST(Standing, ResultsUnchangedWithATenTimesSmallerStep) {
  StandingParams coarse, fine;
  coarse.duration_s = fine.duration_s = 3.0;
  fine.sim.substeps = 10;
  const StandingResult a = runStanding(model(), coarse), b = runStanding(model(), fine);
  EXPECT_NEAR(a.ankle_fz_sum_N, b.ankle_fz_sum_N, 0.01 * std::abs(b.ankle_fz_sum_N));
  EXPECT_LT((a.base_end_m - b.base_end_m).norm(), 0.05e-3);  // 1% of the 5 mm drift bound
  EXPECT_NEAR(a.imu_specific_force_m_s2, b.imu_specific_force_m_s2, 0.01 * duet::kGravity);
}

TEST(Standing, IsDeterministic) {
  StandingParams p;
  p.duration_s = 1.0;
  const StandingResult a = runStanding(model(), p), b = runStanding(model(), p);
  EXPECT_EQ(a.base_end_m, b.base_end_m);
  EXPECT_EQ(a.ankle_fz_sum_N, b.ankle_fz_sum_N);
}

}  // namespace
