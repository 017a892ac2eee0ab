// ZMP preview control (Kajita et al. 2003, integral-action form of Katayama 1985).
// Oracle values: jrl-walkgen's published gain table (tests/test_preview_control.cpp, docs/parameters.md).
#include "duet/robot/preview_control.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "duet/input_error.h"

namespace duet::robot {

namespace detail {

// Not in the public header: the test declares it to measure the iteration count and to check
// the cap behaviour. Solves the DARE
//   P = A'PA - A'PB (r + B'PB)^-1 B'PA + Q
// with the structure-preserving doubling algorithm (SDA). Plain fixed-point Riccati iteration
// does not converge in double precision for this system (four eigenvalues of A at 1, r = 1e-6);
// SDA converges quadratically once A_k starts to shrink.
//   A0 = A, G0 = B r^-1 B', H0 = Q;  W = (I + G H)^-1
//   A <- A W A;  G <- G + A W G A';  H <- H + A' H W A   (all from the previous iterate)
// H converges to P. Q only needs to be positive semi-definite (with (A, Q^1/2) detectable).
// Stops when ||H_new - H||_F <= 1e-14 ||H_new||_F; throws std::runtime_error if that does not
// happen within max_iterations or the iterate is not finite.
Eigen::Matrix4d solveDareSda(const Eigen::Matrix4d& A, const Eigen::Vector4d& B,
                             const Eigen::Matrix4d& Q, double r, int max_iterations,
                             int* iterations_out) {
  constexpr double kRelTol = 1e-14;
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d Ak = A;
  Eigen::Matrix4d Gk = B * B.transpose() / r;
  Eigen::Matrix4d Hk = Q;
  for (int it = 1; it <= max_iterations; ++it) {
    const Eigen::PartialPivLU<Eigen::Matrix4d> lu(I + Gk * Hk);
    const Eigen::Matrix4d WA = lu.solve(Ak);  // W A
    const Eigen::Matrix4d WG = lu.solve(Gk);  // W G
    Eigen::Matrix4d A_next = Ak * WA;
    Eigen::Matrix4d G_next = Gk + Ak * WG * Ak.transpose();
    Eigen::Matrix4d H_next = Hk + Ak.transpose() * Hk * WA;
    // G and H are symmetric in exact arithmetic; keep them so.
    G_next = 0.5 * (G_next + G_next.transpose()).eval();
    H_next = 0.5 * (H_next + H_next.transpose()).eval();
    if (!A_next.allFinite() || !G_next.allFinite() || !H_next.allFinite())
      throw std::runtime_error("preview control: doubling iteration for the Riccati equation "
                               "diverged (non-finite iterate at iteration " +
                               std::to_string(it) + ")");
    const double change = (H_next - Hk).norm();
    const double scale = H_next.norm();
    Ak = A_next;
    Gk = G_next;
    Hk = H_next;
    if (change <= kRelTol * scale) {
      if (iterations_out) *iterations_out = it;
      return Hk;
    }
  }
  throw std::runtime_error("preview control: doubling iteration for the Riccati equation did "
                           "not converge in " +
                           std::to_string(max_iterations) + " iterations");
}

}  // namespace detail

namespace {

constexpr int kMaxSdaIterations = 60;

void validate(const PreviewParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(p.com_height_m))
    throw InputError("preview control: com_height_m must be > 0, got " +
                     std::to_string(p.com_height_m));
  if (!positive(p.period_s))
    throw InputError("preview control: period_s must be > 0, got " + std::to_string(p.period_s));
  if (!positive(p.gravity))
    throw InputError("preview control: gravity must be > 0, got " + std::to_string(p.gravity));
  // q_e > 0 is needed for detectability: the integrated-error mode (eigenvalue 1) is seen only
  // through Q_e.
  if (!positive(p.q_e))
    throw InputError("preview control: q_e must be > 0, got " + std::to_string(p.q_e));
  if (!std::isfinite(p.q_x) || p.q_x < 0)
    throw InputError("preview control: q_x must be >= 0, got " + std::to_string(p.q_x));
  if (!positive(p.r))
    throw InputError("preview control: r must be > 0, got " + std::to_string(p.r));
  if (p.preview_steps < 1)
    throw InputError("preview control: preview_steps must be >= 1, got " +
                     std::to_string(p.preview_steps));
}

// Cart-table model, exact zero-order-hold discretisation for jerk input.
void cartTable(const PreviewParams& p, Eigen::Matrix3d& A, Eigen::Vector3d& B,
               Eigen::RowVector3d& C) {
  const double T = p.period_s;
  A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
  B << T * T * T / 6, T * T / 2, T;
  C << 1, 0, -p.com_height_m / p.gravity;
}

}  // namespace

PreviewGains calcPreviewGains(const PreviewParams& p) {
  validate(p);
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  Eigen::RowVector3d C;
  cartTable(p, A, B, C);

  // Augmented system, state [e(k); dx(k)]: At = [[1, CA], [0, A]], Bt = [CB; B].
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  At(0, 0) = 1;
  At.block<1, 3>(0, 1) = C * A;
  At.block<3, 3>(1, 1) = A;
  Eigen::Vector4d Bt;
  Bt(0) = C.dot(B);
  Bt.tail<3>() = B;
  Eigen::Matrix4d Qt = Eigen::Matrix4d::Zero();
  Qt(0, 0) = p.q_e;
  Qt.block<3, 3>(1, 1) = p.q_x * Eigen::Matrix3d::Identity();
  const Eigen::Vector4d It = Eigen::Vector4d::UnitX();

  PreviewGains g;
  int iterations = 0;
  g.P = detail::solveDareSda(At, Bt, Qt, p.r, kMaxSdaIterations, &iterations);
  const Eigen::Matrix4d& P = g.P;

  const double S = p.r + Bt.dot(P * Bt);                             // R + Bt'P Bt
  const Eigen::RowVector4d K = (Bt.transpose() * P * At) / S;        // [G_I, G_x]
  g.G_I = K(0);
  g.G_x = K.tail<3>();
  const Eigen::Matrix4d Ac = At - Bt * K;                            // closed loop

  g.G_d.resize(static_cast<std::size_t>(p.preview_steps));
  g.G_d[0] = -g.G_I;
  Eigen::Vector4d X = -Ac.transpose() * P * It;                      // X(1)
  for (int l = 2; l <= p.preview_steps; ++l) {
    g.G_d[static_cast<std::size_t>(l - 1)] = Bt.dot(X) / S;         // G_d(l) from X(l-1)
    X = Ac.transpose() * X;                                          // X(l)
  }
  return g;
}

PreviewAxis::PreviewAxis(const PreviewParams& p, const PreviewGains& g, double c0)
    : p_(p), g_(&g) {
  validate(p);
  if (g.G_d.size() != static_cast<std::size_t>(p.preview_steps))
    throw std::runtime_error("preview control: gains have " + std::to_string(g.G_d.size()) +
                             " preview terms, params ask for " +
                             std::to_string(p.preview_steps));
  cartTable(p_, A_, B_, C_);
  x_ << c0, 0, 0;
  tail_gain_ = g.G_x[0];
  for (double gd : g.G_d) tail_gain_ += gd;
}

void PreviewAxis::step(double p_ref_now, const std::vector<double>& p_ref_future) {
  // u(k) = -G_I sum_{i<=k} e(i) - G_x x(k) - sum_{j=1..N_L} G_d(j) p_ref(k+j),
  // e(i) = C x(i) - p_ref(i); then x(k+1) = A x(k) + B u(k).
  error_sum_ += C_.dot(x_) - p_ref_now;
  double preview = 0;
  const std::vector<double>& Gd = g_->G_d;
  const std::size_t n_given = std::min(p_ref_future.size(), Gd.size());
  for (std::size_t j = 0; j < n_given; ++j) preview += Gd[j] * p_ref_future[j];
  const double pad = p_ref_future.empty() ? p_ref_now : p_ref_future.back();
  const double last = n_given < Gd.size() ? pad : p_ref_future[n_given - 1];
  if (n_given < Gd.size()) {
    double tail = 0;
    for (std::size_t j = n_given; j < Gd.size(); ++j) tail += Gd[j];
    preview += tail * pad;
  }
  double u = -g_->G_I * error_sum_ - g_->G_x.dot(x_) - preview;
  if (p_.tail_correction) {
    // The horizon is finite: sum_{j>N_L} G_d(j) = -(G_x[0] + sum_{j<=N_L} G_d(j)) is left out,
    // so a constant reference away from 0 is tracked with a transient (u(0) = -287 c0 at
    // Kajita's settings). Holding the last previewed value beyond the horizon restores it.
    u += tail_gain_ * last;
  }
  x_ = A_ * x_ + B_ * u;
}

double PreviewAxis::zmp() const { return C_.dot(x_); }

}  // namespace duet::robot
