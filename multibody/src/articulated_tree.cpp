#include "duet/multibody/articulated_tree.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace duet::multibody {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat66 = Eigen::Matrix<double, 6, 6>;
using Mat3 = Eigen::Matrix3d;

Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Mat3 cross(const Eigen::Vector3d& v) {
  Mat3 m;
  m << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return m;
}

/// Adds an articulated inertia P about a child's origin to its parent's, about the parent's
/// origin, r = p_child - p_parent: S P S^T with S = [1 [r]x; 0 1], the force shift (a force's
/// moment about the parent origin). By 3x3 blocks, P = [A B; B^T C].
void addShiftedInertia(const Mat66& P, const Eigen::Vector3d& r, Mat66& parent) {
  const Mat3 R = cross(r);
  const Mat3 B_shifted = P.topRightCorner<3, 3>() + R * P.bottomRightCorner<3, 3>();
  parent.topLeftCorner<3, 3>() += P.topLeftCorner<3, 3>() + R * P.topRightCorner<3, 3>().transpose() +
                                  B_shifted * R.transpose();
  parent.topRightCorner<3, 3>() += B_shifted;
  parent.bottomLeftCorner<3, 3>() += B_shifted.transpose();
  parent.bottomRightCorner<3, 3>() += P.bottomRightCorner<3, 3>();
}

bool isIdentity(const SimTK::Transform& X) {
  for (int i = 0; i < 3; ++i) {
    if (X.p()[i] != 0) return false;
    for (int j = 0; j < 3; ++j)
      if (X.R().asMat33()(i, j) != (i == j ? 1.0 : 0.0)) return false;
  }
  return true;
}

}  // namespace

ArticulatedTree::ArticulatedTree(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                 SimTK::MobilizedBodyIndex root,
                                 const std::vector<SimTK::MobilizedBodyIndex>& prescribed) {
  const SimTK::MobilizedBody& root_body = matter.getMobilizedBody(root);
  if (!SimTK::MobilizedBody::Free::isInstanceOf(root_body) ||
      root_body.getParentMobilizedBody().getMobilizedBodyIndex() != SimTK::GroundIndex ||
      !isIdentity(root_body.getDefaultOutboardFrame()))
    throw std::logic_error("ArticulatedTree: body " + std::to_string(int(root)) +
                           " is not a Free mobilizer on Ground with an identity outboard frame");
  R_GF_ = root_body.getDefaultInboardFrame().R();
  std::vector<int> slot(matter.getNumBodies(), -1);  // body index -> index into bodies_
  for (SimTK::MobilizedBodyIndex b = root; b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(b);
    const int parent = b == root ? -1 : slot[body.getParentMobilizedBody().getMobilizedBodyIndex()];
    if (b != root && parent < 0) continue;  // not in this tree
    if (b != root && (!SimTK::MobilizedBody::Pin::isInstanceOf(body) ||
                      !(body.getDefaultOutboardFrame().p() == SimTK::Vec3(0))))
      throw std::logic_error("ArticulatedTree: body " + std::to_string(int(b)) +
                             " is not on a Pin whose axis passes through the body origin");
    const bool given = std::find(prescribed.begin(), prescribed.end(), b) != prescribed.end();
    if (b == root ? body.hasMotion() : body.hasMotion() != given)
      throw std::logic_error("ArticulatedTree: body " + std::to_string(int(b)) +
                             (given ? " is listed as prescribed but has no Motion"
                                    : " has a Motion but is not listed as prescribed"));
    const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
    slot[b] = int(bodies_.size());
    bodies_.push_back(Body{b, &body, parent, int(body.getFirstUIndex(s)), mp.getMass(), mp.getMassCenter(),
                           mp.calcCentralInertia().toMat33(),
                           body.getDefaultOutboardFrame().R().z().asVec3(), given});
  }
  work_.resize(bodies_.size());
}

std::vector<SimTK::MobilizedBodyIndex> ArticulatedTree::bodies() const {
  std::vector<SimTK::MobilizedBodyIndex> out;
  for (const Body& b : bodies_) out.push_back(b.index);
  return out;
}

void ArticulatedTree::calcAccelerations(const SimTK::State& s, const SimTK::Vector& f_u,
                                        const SimTK::Vector_<SimTK::SpatialVec>& F_B, SimTK::Vector& udot,
                                        SimTK::Vector_<SimTK::SpatialVec>& A_GB) const {
  const double* u = s.getU().getContiguousScalarData();
  const double* f = f_u.getContiguousScalarData();
  const SimTK::SpatialVec* F = &F_B[0];
  // Outward: each body's spatial inertia about its origin and velocity-product terms, in Ground.
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    Work& w = work_[k];
    const SimTK::Transform& X_GB = b.body->getBodyTransform(s);
    w.w = b.body->getBodyVelocity(s)[0];
    w.p = toEigen(X_GB.p());
    const SimTK::Mat33 R_GB_simtk = X_GB.R().asMat33();
    Mat3 R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = R_GB_simtk(i, j);
    const Eigen::Vector3d c = R * toEigen(b.p_BC), omega = toEigen(w.w);
    Mat3 I_C;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I_C(i, j) = b.I_C_B(i, j);
    const Mat3 I_O = R * I_C * R.transpose() + b.m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    const Mat3 mC = b.m * cross(c);
    w.P.topLeftCorner<3, 3>() = I_O;
    w.P.topRightCorner<3, 3>() = mC;
    w.P.bottomLeftCorner<3, 3>() = mC.transpose();
    w.P.bottomRightCorner<3, 3>() = b.m * Mat3::Identity();
    // Gyroscopic and centripetal forces (about the origin): [w x I_O w; m w x (w x c)].
    w.z.head<3>() = omega.cross(I_O * omega);
    w.z.tail<3>() = b.m * omega.cross(omega.cross(c));
    for (int i = 0; i < 3; ++i) {
      w.z[i] -= F[b.index][0][i];
      w.z[3 + i] -= F[b.index][1][i];
    }
    if (b.parent < 0) {
      w.c.setZero();  // the root's u are in its inboard frame F, fixed in Ground
      continue;
    }
    // A Pin turns about an axis fixed in the parent through the body origin, so the origin is
    // a point of the parent: its acceleration is the parent's rigid field plus w_P x (w_P x r).
    const Work& parent = work_[b.parent];
    const Eigen::Vector3d w_P = toEigen(parent.w), r = w.p - parent.p;
    const Eigen::Vector3d a_G = R * toEigen(b.axis_B);
    w.a_G = SimTK::Vec3(a_G[0], a_G[1], a_G[2]);
    w.r = SimTK::Vec3(r[0], r[1], r[2]);
    w.c.head<3>() = w_P.cross(a_G * u[b.u]);
    w.c.tail<3>() = w_P.cross(w_P.cross(r));
  }
  double* ud = udot.updContiguousScalarData();
  // Inward: articulated inertias and bias forces, each Pin's own mobility eliminated.
  for (std::size_t k = bodies_.size() - 1; k > 0; --k) {
    const Body& b = bodies_[k];
    Work& w = work_[k];
    const Eigen::Vector3d a = toEigen(w.a_G);
    const Vec6 PH = w.P.leftCols<3>() * a;  // H = [a; 0]
    Work& parent = work_[b.parent];
    const Eigen::Vector3d r = toEigen(w.r);
    Vec6 z_plus;
    if (b.prescribed) {  // udot known: the joint passes the body's whole inertia on
      z_plus = w.z + w.P * w.c + PH * ud[b.u];
    } else {
      const double D = a.dot(PH.head<3>());
      const double eps = f[b.u] - a.dot(w.z.head<3>());
      w.G = PH / D;
      w.nu = eps / D;
      w.P.noalias() -= PH * w.G.transpose();  // P becomes P+, what the parent sees
      z_plus = w.z + w.P * w.c + w.G * eps;
    }
    addShiftedInertia(w.P, r, parent.P);
    parent.z.head<3>() += z_plus.head<3>() + r.cross(Eigen::Vector3d(z_plus.tail<3>()));
    parent.z.tail<3>() += z_plus.tail<3>();
  }
  // The root: P A + z = H f_u, H = diag(R_GF, R_GF) mapping its u (in F) to Ground.
  const Body& root = bodies_[0];
  Work& w0 = work_[0];
  const SimTK::Vec3 f_w = R_GF_ * SimTK::Vec3(f[root.u], f[root.u + 1], f[root.u + 2]);
  const SimTK::Vec3 f_v = R_GF_ * SimTK::Vec3(f[root.u + 3], f[root.u + 4], f[root.u + 5]);
  Vec6 rhs;
  rhs << f_w[0], f_w[1], f_w[2], f_v[0], f_v[1], f_v[2];
  w0.A = w0.P.llt().solve(rhs - w0.z);  // P: symmetric positive definite
  const SimTK::Vec3 alpha_F = ~R_GF_ * SimTK::Vec3(w0.A[0], w0.A[1], w0.A[2]);
  const SimTK::Vec3 a_F = ~R_GF_ * SimTK::Vec3(w0.A[3], w0.A[4], w0.A[5]);
  for (int i = 0; i < 3; ++i) {
    ud[root.u + i] = alpha_F[i];
    ud[root.u + 3 + i] = a_F[i];
  }
  // Outward: each Pin's acceleration given its parent's.
  SimTK::SpatialVec* A_out = &A_GB[0];
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    Work& w = work_[k];
    if (b.parent >= 0) {
      const Vec6& A_P = work_[b.parent].A;
      const Eigen::Vector3d r = toEigen(w.r), alpha_P = A_P.head<3>();
      Vec6 A_prime;
      A_prime.head<3>() = alpha_P;
      A_prime.tail<3>() = Eigen::Vector3d(A_P.tail<3>()) + alpha_P.cross(r);
      A_prime += w.c;
      const double udot_k = b.prescribed ? ud[b.u] : w.nu - w.G.dot(A_prime);
      ud[b.u] = udot_k;
      w.A = A_prime;
      w.A.head<3>() += toEigen(w.a_G) * udot_k;
    }
    A_out[b.index] = SimTK::SpatialVec(SimTK::Vec3(w.A[0], w.A[1], w.A[2]), SimTK::Vec3(w.A[3], w.A[4], w.A[5]));
  }
}

void ArticulatedTree::multiplyByJacobianTranspose(const SimTK::State& s,
                                                  const SimTK::Vector_<SimTK::SpatialVec>& F_B,
                                                  SimTK::Vector& f) const {
  // Each body's force and its subtree's, moved to its origin: a Pin takes the moment about its
  // axis (H = [a; 0] at the body origin), the Free root all six in its F frame.
  const SimTK::SpatialVec* F = &F_B[0];
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    Work& w = work_[k];
    const SimTK::Transform& X_GB = b.body->getBodyTransform(s);
    w.p = toEigen(X_GB.p());
    if (b.parent >= 0) w.a_G = X_GB.R() * b.axis_B;
    for (int i = 0; i < 3; ++i) {
      w.z[i] = F[b.index][0][i];
      w.z[3 + i] = F[b.index][1][i];
    }
  }
  double* out = f.updContiguousScalarData();
  for (std::size_t k = bodies_.size() - 1; k > 0; --k) {
    const Body& b = bodies_[k];
    const Work& w = work_[k];
    Work& parent = work_[b.parent];
    out[b.u] = toEigen(w.a_G).dot(w.z.head<3>());
    const Eigen::Vector3d r = w.p - parent.p, force = w.z.tail<3>();
    parent.z.head<3>() += w.z.head<3>() + r.cross(force);
    parent.z.tail<3>() += force;
  }
  const Body& root = bodies_[0];
  const Vec6& F0 = work_[0].z;
  const SimTK::Vec3 torque_F = ~R_GF_ * SimTK::Vec3(F0[0], F0[1], F0[2]);
  const SimTK::Vec3 force_F = ~R_GF_ * SimTK::Vec3(F0[3], F0[4], F0[5]);
  for (int i = 0; i < 3; ++i) {
    out[root.u + i] = torque_F[i];
    out[root.u + 3 + i] = force_F[i];
  }
}

}  // namespace duet::multibody
