#pragma once
// Compliant foot-ground contact: each corner of a contact box touching the ground plane z = 0
// gets a spring-damper normal force and an elastic-plastic ("anchor") friction force, which
// sticks without creep below mu * f_n and slides at mu * f_n above it.
//
// The anchors are the element's state and live in the Simbody State, as an auto-update
// discrete variable (SimTK::State::allocateAutoUpdateDiscreteVariable): the force evaluation
// at Dynamics reads the anchors of the state and writes the ones it implies into the
// variable's update cache entry; State::autoUpdateDiscreteVariables() (once per step, before
// the state is advanced) makes them the state's. A copied State carries its own anchors.

#include <Simbody.h>

#include <optional>
#include <vector>

namespace duet::coupling {

/// Per-corner contact law parameters (docs/parameters.md gives each one's source).
struct GroundContactParams {
  double normal_stiffness_N_per_m = 5e5;
  double normal_damping_N_s_per_m = 6e3;
  double tangential_stiffness_N_per_m = 1e5;
  double tangential_damping_N_s_per_m = 1e3;
  double friction_coefficient = 0.8;
};

/// The force element. Add every box before the system's realizeTopology().
class GroundContact : public SimTK::Force::Custom::Implementation {
 public:
  /// `forces` is the subsystem the element is added to; it holds the element's state.
  GroundContact(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Subsystem& forces,
                GroundContactParams p);

  /// Adds a box of full side lengths `size` posed at X_BC on `body`, with its own contact law
  /// parameters or the element's; returns its index.
  int addBox(SimTK::MobilizedBodyIndex body, const SimTK::Transform& X_BC, const SimTK::Vec3& size,
             const std::optional<GroundContactParams>& params = {});
  int numBoxes() const { return int(boxes_.size()); }

  /// Net contact wrench on box i, [torque about the box's own frame origin; force], in Ground.
  /// Requires the Velocity stage (calls the force law).
  SimTK::SpatialVec calcBoxWrenchInGround(const SimTK::State& s, int box) const;
  /// The 8 corners of box i in Ground (Position stage).
  std::vector<SimTK::Vec3> findBoxCornersInGround(const SimTK::State& s, int box) const;
  const GroundContactParams& params() const { return params_; }
  /// Box i's body and its 8 corners in that body's frame (an independent engine's twin of the
  /// scene puts its contact points there).
  SimTK::MobilizedBodyIndex boxBody(int box) const { return boxes_[std::size_t(box)].body; }
  const std::vector<SimTK::Vec3>& boxCornersOnBody(int box) const { return boxes_[std::size_t(box)].corners_B; }
  /// Box i's contact law parameters.
  const GroundContactParams& boxParams(int box) const { return boxes_[std::size_t(box)].params; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates the anchors in the state (all corners unanchored).
  void realizeTopology(SimTK::State& s) const override;

  /// One corner's friction state: whether it sticks, and to which ground point (x, y) the
  /// tangential spring pulls it. Corners off the ground are not anchored.
  struct Anchor {
    bool anchored = false;
    SimTK::Vec2 point_G{0};
  };
  /// The anchors in the state, corner by corner, box after box (8 per box).
  const std::vector<Anchor>& getAnchors(const SimTK::State& s) const;

 private:
  struct Box {
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BC;
    std::vector<SimTK::Vec3> corners_B;  ///< the 8 corners on the body
    GroundContactParams params;
    int first_anchor = 0;                ///< index of its first corner in the anchors
  };
  struct BodyKinematics {
    SimTK::Transform X_GB;
    SimTK::SpatialVec V_GB;  ///< [w; v of the body origin], Ground
  };
  BodyKinematics kinematics(const SimTK::State& s, const Box& b) const;
  /// Force on corner p_B (Ground) with the anchor a, and the anchor it implies.
  SimTK::Vec3 calcCornerForce(const BodyKinematics& k, const SimTK::Vec3& p_B, const Anchor& a,
                              const GroundContactParams& params, Anchor* next) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::Subsystem& forces_;
  GroundContactParams params_;
  std::vector<Box> boxes_;
  int num_corners_ = 0;
  mutable SimTK::DiscreteVariableIndex anchors_;  ///< set by realizeTopology
};

}  // namespace duet::coupling
