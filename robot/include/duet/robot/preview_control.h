#pragma once
// ZMP preview control after Kajita et al. 2003 in its integral-action form (Katayama 1985):
// a cart-table model per horizontal axis, jerk input, gains from a discrete algebraic Riccati
// equation solved by a structure-preserving doubling algorithm. Pure math, no Simbody.

#include <Eigen/Dense>

#include <vector>

namespace duet::robot {

struct PreviewParams {
  double com_height_m = 0.814;   ///< z_c
  double period_s = 0.005;       ///< T (PAL's walking controller runs at 200 Hz)
  double gravity = 9.81;         ///< m/s^2
  double q_e = 1.0;              ///< weight on the integrated ZMP error
  double q_x = 0.0;              ///< weight on the state increment
  double r = 1e-6;               ///< weight on the jerk increment
  int preview_steps = 320;       ///< N_L (1.6 s at 5 ms)
  /// Treat the reference as held at its last previewed value beyond the horizon (adds the
  /// truncated tail of the preview sum). Off reproduces Kajita's finite-horizon law exactly.
  bool tail_correction = true;
};

/// Gains, in Kajita's indexing: u(k) = -G_I sum_{i<=k} e(i) - G_x x(k) - sum_{j=1..N_L} G_d(j) p_ref(k+j).
struct PreviewGains {
  double G_I = 0;
  Eigen::RowVector3d G_x = Eigen::RowVector3d::Zero();
  std::vector<double> G_d;  ///< G_d[j-1] = G_d(j), j = 1..N_L
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();  ///< Riccati solution of the augmented system
};

/// Solves the augmented DARE and the preview gains. @throws std::runtime_error if the doubling
/// iteration does not converge.
PreviewGains calcPreviewGains(const PreviewParams& p);

/// One axis of the cart-table model driven by the preview law. x = [c, cdot, cddot].
class PreviewAxis {
 public:
  PreviewAxis(const PreviewParams& p, const PreviewGains& g, double c0);
  /// Advances one period. `p_ref_future[j-1]` = p_ref(k+j) for j = 1..N_L (shorter vectors are
  /// padded with their last value); `p_ref_now` = p_ref(k).
  void step(double p_ref_now, const std::vector<double>& p_ref_future);
  const Eigen::Vector3d& state() const { return x_; }  ///< [c, cdot, cddot] after the step
  double zmp() const;                                  ///< C x, the model ZMP
 private:
  PreviewParams p_;
  const PreviewGains* g_;
  Eigen::Matrix3d A_;
  Eigen::Vector3d B_, x_;
  Eigen::RowVector3d C_;
  double error_sum_ = 0;
  double tail_gain_ = 0;  ///< G_x[0] + sum G_d: the truncated tail's weight
};

}  // namespace duet::robot
