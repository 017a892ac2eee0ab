#pragma once
// Palm-on-palm contact between the follower's hands and the robot's: a point on each human
// palm against the plane of the robot palm under it. Normal: spring-damper that pushes, and
// once the hands are held also pulls up to the grip force (the fingers wrapped around the
// partner's hand), so held hands separate only when pulled apart harder than the grip.
// Tangential: elastic-plastic anchor spring (as the ground contact) limited by
// mu (max(f_n, 0) + grip), so the hands can slip. The two bodies receive
// equal and opposite forces at the same point (Newton's third law by construction).
//
// Each pair's grip and anchor are the element's state, kept in the Simbody State as an
// auto-update discrete variable, as GroundContact's anchors (ground_contact.h says how).

#include <Simbody.h>

#include <array>
#include <vector>

namespace duet::coupling {

/// docs/parameters.md gives each value's source.
struct HandContactParams {
  double normal_stiffness_N_per_m = 1e4;
  double normal_damping_N_s_per_m = 60;
  double tangential_stiffness_N_per_m = 1e4;
  double tangential_damping_N_s_per_m = 60;
  double friction_coefficient = 0.8;
  double grip_force_N = 10;
  double release_gap_m = 0.02;  ///< held palms let go beyond this separation
};

class HandContact : public SimTK::Force::Custom::Implementation {
 public:
  /// `forces` is the subsystem the element is added to; it holds the element's state. Add
  /// every pair before the system's realizeTopology().
  HandContact(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Subsystem& forces,
              HandContactParams p);

  /// A human palm point p_H on body `human` against the robot palm frame X_RP on body `robot`
  /// (its +y axis is the palm's outward normal). Returns the pair's index.
  int addPair(SimTK::MobilizedBodyIndex human, const SimTK::Vec3& p_H, SimTK::MobilizedBodyIndex robot,
              const SimTK::Transform& X_RP);

  struct Reading {
    SimTK::Vec3 f_on_human_G{0};  ///< N, Ground; the robot palm gets the opposite
    SimTK::Vec3 point_G{0};       ///< where it acts (the human palm point), Ground
    SimTK::Vec3 v_human_G{0};     ///< velocity of that point of the human hand, Ground
    double penetration_m = 0;     ///< > 0 in contact
    bool slipping = false;
  };
  /// The pair's force at state s (Velocity stage).
  Reading calcReading(const SimTK::State& s, int pair) const;
  /// Integrates each pair's damping as backward Euler for the explicit step h (s):
  /// c / (1 + h c / m), with m the human palm point's smallest effective mass at s
  /// (1 / the largest eigenvalue of J M^-1 J^T, all joints free). Tends to c as h -> 0; the
  /// light hand, turning about the wrist, rings at h = 2 ms otherwise. Needs s at Position.
  void useStepDamping(const SimTK::State& s, double h);
  int numPairs() const { return int(pairs_.size()); }

  /// One pair's geometry and the damping it applies (after useStepDamping).
  struct Pair {
    SimTK::MobilizedBodyIndex human, robot;
    SimTK::Vec3 p_H;
    SimTK::Transform X_RP;
    double normal_damping = 0, tangential_damping = 0;  ///< N s/m, as applied (useStepDamping)
  };
  const Pair& getPair(int pair) const { return pairs_[std::size_t(pair)]; }
  const HandContactParams& params() const { return p_; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates the pairs' state (no pair held).
  void realizeTopology(SimTK::State& s) const override;

  /// One pair's state: whether the hands are held (in contact at the last step), and the stuck
  /// point of the tangential spring, on the robot body (its frame R).
  struct Anchor {
    bool anchored = false;
    SimTK::Vec3 point_R{0};
  };
  /// The pairs' state in `s`, by pair index.
  const std::vector<Anchor>& getAnchors(const SimTK::State& s) const;

 private:
  /// The pair's force with state a; `next` gets the state it implies (untouched when the hands
  /// are apart).
  Reading calc(const SimTK::State& s, const Pair& pair, const Anchor& a, Anchor* next) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::Subsystem& forces_;
  HandContactParams p_;
  std::vector<Pair> pairs_;
  mutable SimTK::DiscreteVariableIndex anchors_;  ///< set by realizeTopology
};

}  // namespace duet::coupling
