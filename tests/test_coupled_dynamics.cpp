// The coupled system's forward dynamics, solved tree by tree (CoSimulation::evaluate): the
// robot by Newton-Euler for its free base, the follower by multibody::ArticulatedTree. No
// constraint joins the trees, so the mass matrix is block diagonal and the split must give
// Simbody's articulated-body solve of the whole system, to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "duet/coupling/simulation.h"
#include "duet/experiments/config.h"
#include "duet/experiments/trial.h"
#include "duet/multibody/articulated_tree.h"  // the follower's solve
#include "support/duet_test_support.h"

namespace {

using namespace duet;

struct Difference {
  double udot = 0, A = 0;  ///< largest difference over the largest magnitude (infinity norms)
  double JtF = 0;          ///< the same for the follower's J^T F
};

/// The split against Simbody's solve on a copy of the simulation's state.
Difference compareWithSimbody(const coupling::CoSimulation& sim) {
  SimTK::State s = sim.getState();
  const SimTK::MultibodySystem& system = sim.system();
  system.realize(s, SimTK::Stage::Dynamics);
  const SimTK::Vector& f_u = system.getMobilityForces(s, SimTK::Stage::Dynamics);
  const SimTK::Vector_<SimTK::SpatialVec>& F_B = system.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  SimTK::Vector udot_ref, udot;
  SimTK::Vector_<SimTK::SpatialVec> A_ref, A;
  sim.matter().calcAccelerationIgnoringConstraints(s, f_u, F_B, udot_ref, A_ref);
  sim.calcAccelerations(s, udot, A);
  double du = 0, u_max = 0, dA = 0, A_max = 0;
  for (int i = 0; i < udot.size(); ++i) {
    du = std::max(du, std::abs(udot[i] - udot_ref[i]));
    u_max = std::max(u_max, std::abs(udot_ref[i]));
  }
  for (int b = 1; b < A.size(); ++b)
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 3; ++i) {
        dA = std::max(dA, std::abs(A[b][k][i] - A_ref[b][k][i]));
        A_max = std::max(A_max, std::abs(A_ref[b][k][i]));
      }
  // J^T F on the follower's tree for forces and moments on every body of the system (varied
  // by body, of the size of the follower's weights and their moments).
  SimTK::Vector_<SimTK::SpatialVec> F(sim.matter().getNumBodies());
  for (int b = 0; b < F.size(); ++b)
    F[b] = SimTK::SpatialVec(SimTK::Vec3(std::sin(b), std::cos(2.0 * b), 0.5),
                             SimTK::Vec3(10 * std::cos(b), 5 * std::sin(3.0 * b), -50));
  const multibody::ArticulatedTree follower(sim.matter(), s, sim.partner()->root(),
                                            sim.partner()->servoedJointBodies());
  SimTK::Vector JtF_ref, JtF(s.getNU(), 0.0);
  sim.matter().multiplyBySystemJacobianTranspose(s, F, JtF_ref);
  follower.multiplyByJacobianTranspose(s, F, JtF);
  double dJ = 0, J_max = 0;
  for (SimTK::MobilizedBodyIndex b : follower.bodies()) {
    const SimTK::MobilizedBody& body = sim.matter().getMobilizedBody(b);
    for (int i = body.getFirstUIndex(s); i < body.getFirstUIndex(s) + body.getNumU(s); ++i) {
      dJ = std::max(dJ, std::abs(JtF[i] - JtF_ref[i]));
      J_max = std::max(J_max, std::abs(JtF_ref[i]));
    }
  }
  return {du / u_max, dA / A_max, dJ / J_max};
}

// Every 0.25 s of an 8-s HW trial (and the follower's J^T F, its gravity compensation's) with the follower holding hands (both stand, then step: the
// samples fall in double support and in swing alike). 1e-10 relative: both solves are exact,
// so they differ by round-off (~1e-15 of the largest acceleration, times the tree's depth).
TEST(Simulation, TreeByTreeSolveEqualsTheArticulatedBodySolveOfTheCoupledSystem) {
  experiments::TrialParams p = experiments::defaultTrialParams();
  ASSERT_TRUE(p.with_partner);
  p.leading->signals = robot::SignalSet::parse("HW");
  p.duration_s = 8;
  p.sample_rate_hz = 4;
  int compared = 0;
  Difference worst;
  p.on_sample = [&](const coupling::CoSimulation& sim) {
    const Difference d = compareWithSimbody(sim);
    worst.udot = std::max(worst.udot, d.udot);
    worst.A = std::max(worst.A, d.A);
    worst.JtF = std::max(worst.JtF, d.JtF);
    ++compared;
  };
  const auto r = experiments::runTrial(test::reemc(), p);
  EXPECT_FALSE(r.follower.fell);
  EXPECT_GT(r.follower.steps, 0);  // the follower stepped during the samples
  EXPECT_GE(compared, 30);
  EXPECT_LT(worst.udot, 1e-10);
  EXPECT_LT(worst.A, 1e-10);
  EXPECT_LT(worst.JtF, 1e-12);  // one pass of sums: round-off of the largest term
  std::cout << "largest relative difference: udot " << worst.udot << ", A_GB " << worst.A
            << ", follower J^T F " << worst.JtF << "\n";
}

TEST(Simulation, ArticulatedTreeRejectsATreeItCannotSolve) {
  const coupling::CoSimulation sim(test::reemc());  // Ground (index 0) is not a Free mobilizer
  EXPECT_THROW(multibody::ArticulatedTree(sim.matter(), sim.getState(), SimTK::GroundIndex), std::logic_error);
  // The robot's joints are servoed (a Motion each): unlisted, they cannot be solved as free.
  EXPECT_THROW(multibody::ArticulatedTree(sim.matter(), sim.getState(), sim.robot().built().root), std::logic_error);
}

}  // namespace
