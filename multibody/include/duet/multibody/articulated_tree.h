#pragma once
// Forward dynamics of one tree of a larger Simbody system, alone: a Free root under Ground and
// Pin joints below it (the follower as multibody::buildMultibody builds it). Trees that share no
// constraint have a block-diagonal mass matrix, so each can be solved by itself; this one is
// solved by the articulated-body algorithm, O(bodies), in Ground, about each body's origin.

#include <Eigen/Core>
#include <Simbody.h>

#include <vector>

namespace duet::multibody {

/// The articulated-body solve of one tree (Featherstone 2008, ch. 7, in Simbody's convention:
/// spatial vectors [angular; linear] in Ground, about the body origin). Gives the same udot and
/// A_GB as SimbodyMatterSubsystem::calcAccelerationIgnoringConstraints for the tree's
/// mobilities (equal to rounding), without the work that solve spends on the rest of the system
/// (on Debian's Simbody, whose cache look-ups keep their debug checks, it also skips its
/// articulated-inertia cache). Joints whose motion is prescribed at acceleration level (a
/// Motion, e.g. multibody::addJointServo) take their udot from the caller.
class ArticulatedTree {
 public:
  /// The tree whose root is `root`, a MobilizedBody::Free child of Ground with an identity
  /// outboard frame; every other body of it on a MobilizedBody::Pin whose outboard frame's origin
  /// is the body's origin (as buildMultibody makes them). `prescribed`: the tree's bodies whose
  /// Pin has a Motion; no other body of the tree may have one. `s` realized to Model stage at
  /// least (mass properties are read now and taken as fixed). @throws std::logic_error when the tree is not of that kind.
  ArticulatedTree(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                  SimTK::MobilizedBodyIndex root,
                  const std::vector<SimTK::MobilizedBodyIndex>& prescribed = {});

  /// Writes the tree's entries of udot and A_GB (sized to the system's mobilities and bodies;
  /// the other entries are left as they are) from the system's applied mobility forces f_u (the
  /// tree's entries used) and body forces F_B (Ground, at the body origins). The prescribed
  /// joints' udot entries are read: the caller writes them first. Velocity stage for the
  /// state, the forces as of the Dynamics stage.
  void calcAccelerations(const SimTK::State& s, const SimTK::Vector& f_u,
                         const SimTK::Vector_<SimTK::SpatialVec>& F_B, SimTK::Vector& udot,
                         SimTK::Vector_<SimTK::SpatialVec>& A_GB) const;

  /// Generalized forces f = J^T F_B of body forces F_B (Ground, at the body origins; the
  /// tree's entries read) on the tree's mobilities: what Simbody's
  /// multiplyBySystemJacobianTranspose gives for them, walking this tree alone. Writes the
  /// tree's entries of f (sized to the system's mobilities). Position stage.
  void multiplyByJacobianTranspose(const SimTK::State& s, const SimTK::Vector_<SimTK::SpatialVec>& F_B,
                                   SimTK::Vector& f) const;

  /// The tree's bodies, root first, every parent before its children.
  std::vector<SimTK::MobilizedBodyIndex> bodies() const;

 private:
  struct Body {
    SimTK::MobilizedBodyIndex index;
    const SimTK::MobilizedBody* body;
    int parent;          ///< index into bodies_, -1 for the root
    int u;               ///< first mobility
    double m;
    SimTK::Vec3 p_BC;    ///< mass centre, body frame, m
    SimTK::Mat33 I_C_B;  ///< central inertia, body frame, kg m^2
    SimTK::Vec3 axis_B;  ///< a Pin's rotation axis (its M frame's z), body frame
    bool prescribed;     ///< its udot is given (a Motion)
  };
  std::vector<Body> bodies_;
  SimTK::Rotation R_GF_;  ///< the root's inboard frame in Ground (its u are in F)
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat66 = Eigen::Matrix<double, 6, 6>;
  struct Work {  ///< per-body quantities of one solve, kept to avoid allocation
    Mat66 P;          ///< articulated inertia about the body origin, Ground
    Vec6 z;           ///< articulated bias force
    Vec6 c;           ///< velocity-product acceleration of the body given its parent's
    Vec6 G;           ///< P H / D
    Vec6 A;           ///< spatial acceleration
    SimTK::Vec3 a_G;  ///< the Pin's axis, Ground
    SimTK::Vec3 r;    ///< the body origin from its parent's, Ground, m
    SimTK::Vec3 w;    ///< angular velocity, Ground
    Eigen::Vector3d p;  ///< origin, Ground, m
    double nu = 0;    ///< (f_u - H^T z) / D
  };
  mutable std::vector<Work> work_;
};

}  // namespace duet::multibody
