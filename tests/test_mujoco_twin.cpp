// duet bench's MuJoCo twin of the coupled standing scene (mujoco_twin/twin.h): it is the same
// system as duet's (the same degrees of freedom and mass), and it holds both bodies standing.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/constants.h"
#include "duet/experiments/bench.h"
#include "duet/mujoco_twin/twin.h"
#include "support/duet_test_support.h"

namespace {

using duet::mujoco_twin::Twin;

TEST(MujocoTwin, HasDuetsDegreesOfFreedomAndMass) {
  const auto sim = duet::experiments::makeCoupledHold(duet::test::reemc());
  const Twin twin(*sim);
  EXPECT_EQ(twin.numDofs(), sim->getState().getNU());
  const double mass = sim->matter().calcSystemMass(sim->getState());
  // Masses are copied in %.17g text: equal to round-off.
  EXPECT_NEAR(twin.totalMass(), mass, 1e-12 * mass);
  EXPECT_EQ(twin.rootPositions().size(), 2u);  // robot and follower, each on a freejoint
}

TEST(MujocoTwin, HoldsBothBodiesStandingForTwoSeconds) {
  const auto sim = duet::experiments::makeCoupledHold(duet::test::reemc());
  Twin twin(*sim);
  const auto start = twin.rootPositions();
  const double weight = twin.totalMass() * duet::kGravity;
  double fz = 0;
  int averaged = 0;
  while (twin.time() < 2.0 - 1e-9) {
    twin.step();
    // The last 0.5 s: a settled stance carries the weight; averaging spans the contacts'
    // residual oscillation (their period at MuJoCo's 4-ms time constant is ~25 ms).
    if (twin.time() > 1.5) fz += twin.calcVerticalContactForce(), ++averaged;
  }
  ASSERT_GT(averaged, 0);
  EXPECT_NEAR(fz / averaged, weight, 0.01 * weight);  // the 1%
  const auto end = twin.rootPositions();
  for (std::size_t i = 0; i < end.size(); ++i) {
    // No fall: a fall drops the pelvis by tens of cm; the soft contacts settle by millimetres.
    EXPECT_LT(std::abs(end[i][2] - start[i][2]), 0.02) << "root " << i;
  }
  // A fall tilts the pelvis by tens of degrees. Without its balance controller the follower,
  // legs held at the placed angles, settles leaning back by 2.6 deg (measured), duet's follower
  // is rebalanced by its controller.
  EXPECT_LT(twin.maxRootTilt(), 0.1);  // rad, about 6 deg
}

}  // namespace
