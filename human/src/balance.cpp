#include "duet/human/balance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "duet/constants.h"
#include "duet/input_error.h"

namespace duet::human {
namespace {

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
  return Eigen::Rotation2Dd(yaw) * v;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The point of the convex polygon closest to p (p itself when inside).
Eigen::Vector2d clipToPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool inside = true;
  for (std::size_t i = 0; i < poly.size(); ++i)
    if (cross(poly[(i + 1) % poly.size()] - poly[i], p - poly[i]) < 0) inside = false;
  if (inside) return p;
  Eigen::Vector2d best = poly[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const double s = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-18), 0.0, 1.0);
    const Eigen::Vector2d c = a + s * (b - a);
    if ((c - p).norm() < best_d) {
      best_d = (c - p).norm();
      best = c;
    }
  }
  return best;
}

/// a + s (b - a), position and yaw.
FootPose interpolate(const FootPose& a, const FootPose& b, double s) {
  return {a.p + s * (b.p - a.p), a.yaw + s * (b.yaw - a.yaw)};
}

double smoothstep5(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

}  // namespace

std::vector<Eigen::Vector2d> calcConvexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (const Eigen::Vector2d& p : pts) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p - h[k - 2]) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

BalanceController::BalanceController(BalanceParams p, SoleShape sole, std::array<FootPose, 2> feet,
                                     const Eigen::Vector2d& com)
    : p_(p), sole_(sole), feet_(feet), x_(com), v_(Eigen::Vector2d::Zero()) {
  if (!(p_.com_height_m > 0) || !(p_.mass_kg > 0) || !(p_.swing_s > 0) || !(p_.weight_shift_s >= 0) ||
      !(p_.double_support_s >= 0) || !(p_.dcm_gain_per_s > 0))
    throw InputError("human balance: COM height, mass, swing time and DCM gain must be > 0");
  omega_ = std::sqrt(kGravity / p_.com_height_m);
  knots_ = {{0.0, 0.5 * (calcSoleCenter(feet_[0]) + calcSoleCenter(feet_[1]))}};
}

Eigen::Vector2d BalanceController::calcSoleCenter(const FootPose& f) const {
  return f.p + rotate(f.yaw, sole_.center);
}

std::vector<Eigen::Vector2d> BalanceController::calcSupportPolygon(bool left_down, bool right_down) const {
  std::vector<Eigen::Vector2d> corners;
  const Eigen::Vector2d half = 0.5 * sole_.size - Eigen::Vector2d::Constant(p_.support_margin_m);
  for (int side = 0; side < 2; ++side) {
    if (!(side == 0 ? left_down : right_down)) continue;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d c(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y());
      corners.push_back(feet_[side].p + rotate(feet_[side].yaw, sole_.center + c));
    }
  }
  return calcConvexHull(corners);
}

Eigen::Vector2d BalanceController::calcZmpReference(double t) const {
  if (t <= knots_.front().t) return knots_.front().p;
  for (std::size_t i = 1; i < knots_.size(); ++i)
    if (t < knots_[i].t) {
      const double s = (t - knots_[i - 1].t) / (knots_[i].t - knots_[i - 1].t);
      return knots_[i - 1].p + s * (knots_[i].p - knots_[i - 1].p);
    }
  return knots_.back().p;
}

Eigen::Vector2d BalanceController::calcDcmReference(double t) const {
  // xi' = w (xi - p): backward over the horizon with p held constant across each 5-ms cell,
  // from xi = p at the horizon's end (the plan holds still beyond it).
  const double cell = 5e-3;
  const int n = std::max(1, int(std::lround(p_.preview_s / cell)));
  const double decay = std::exp(-omega_ * cell);
  Eigen::Vector2d xi = calcZmpReference(t + n * cell);
  for (int k = n - 1; k >= 0; --k) {
    const Eigen::Vector2d pk = calcZmpReference(t + (k + 0.5) * cell);
    xi = pk + (xi - pk) * decay;
  }
  return xi;
}

void BalanceController::planZmp(double t) {
  const Step& s = *step_;
  const Eigen::Vector2d stance = calcSoleCenter(feet_[1 - s.foot]);
  const Eigen::Vector2d mid = 0.5 * (stance + calcSoleCenter(s.to));
  knots_ = {{t, calcZmpReference(t)}, {s.t_lift, stance}, {s.t_land, stance}, {s.t_done, mid}};
}

void BalanceController::startStep(int foot, const FootPose& target, double t) {
  if (!isStanding(t) || foot < 0 || foot > 1) return;
  Step s;
  s.foot = foot;
  s.from = feet_[foot];
  s.to = target;
  s.t_start = t;
  s.t_lift = t + p_.weight_shift_s;
  s.t_land = s.t_lift + p_.swing_s;
  s.t_done = s.t_land + p_.double_support_s;
  s.aim_from = target;
  s.t_aim = s.t_lift;
  step_ = s;
  planZmp(t);
}

bool BalanceController::changeStep(int foot, const FootPose& target, double t) {
  if (!step_ || step_->lifted || foot < 0 || foot > 1) return false;
  // A whole weight shift again, from where the ZMP is: a quicker shift in what is left of it
  // made the follower fall (docs/follower.md).
  step_.reset();
  startStep(foot, target, t);
  return true;
}

bool BalanceController::retarget(const FootPose& target, double t) {
  if (!step_ || t >= step_->t_lift + p_.retarget_until * p_.swing_s || step_->landed) return false;
  Step& s = *step_;
  if (s.lifted && (target.p != s.to.p || target.yaw != s.to.yaw)) {
    // The path keeps its timing; its end moves from where it is now to the new target by the
    // landing, smoothly (zero rate at t), so the foot's velocity stays continuous.
    s.aim_from = calcAim(s, t);
    s.t_aim = t;
  } else if (!s.lifted) {
    s.aim_from = target;
  }
  s.to = target;
  knots_.back().p = 0.5 * (calcSoleCenter(feet_[1 - step_->foot]) + calcSoleCenter(target));
  return true;
}

FootPose BalanceController::calcAim(const Step& step, double t) const {
  return interpolate(step.aim_from, step.to, smoothstep5((t - step.t_aim) / std::max(step.t_land - step.t_aim, 1e-9)));
}

FootPose BalanceController::calcSwingPose(const Step& step, double t) const {
  return interpolate(step.from, calcAim(step, t), smoothstep5((t - step.t_lift) / p_.swing_s));
}

Eigen::Isometry3d BalanceController::calcAnkleTarget(int foot, double t) const {
  FootPose f = feet_[foot];
  double z = 0;
  if (step_ && step_->foot == foot && step_->lifted && !step_->landed) {
    const double tau = std::clamp((t - step_->t_lift) / p_.swing_s, 0.0, 1.0);
    f = calcSwingPose(*step_, t);
    z = p_.step_height_m * 64 * std::pow(tau * (1 - tau), 3);
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(f.p.x(), f.p.y(), sole_.ankle_height_m + z);
  X.linear() = Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

BalanceController::Output BalanceController::update(double t, double dt, const Eigen::Vector2d& hand_force,
                                                    const Eigen::Vector2d* com_measured,
                                                    const Eigen::Vector2d* com_velocity_measured) {
  Output out;
  const double blend = std::min(1.0, p_.measured_blend_per_s * dt);
  if (com_measured) x_ += blend * (*com_measured - x_);
  if (com_velocity_measured) v_ += blend * (*com_velocity_measured - v_);
  if (step_) {
    Step& s = *step_;
    if (!s.lifted && t >= s.t_lift) {
      s.lifted = out.liftoff = true;
      out.foot = s.foot;
    }
    if (s.lifted && !s.landed && t >= s.t_land) {
      s.landed = out.landing = true;
      out.foot = s.foot;
      feet_[s.foot] = s.to;
    }
  }
  const bool swinging = step_ && step_->lifted && !step_->landed;
  const int swing_foot = swinging ? step_->foot : -1;
  out.swinging = {swing_foot == 0, swing_foot == 1};

  const Eigen::Vector2d p_ref = calcZmpReference(t);
  out.dcm_ref = calcDcmReference(t);
  out.dcm = x_ + v_ / omega_;
  const Eigen::Vector2d p = p_ref + (1 + p_.dcm_gain_per_s / omega_) * (out.dcm - out.dcm_ref);
  out.zmp = clipToPolygon(p, calcSupportPolygon(swing_foot != 0, swing_foot != 1));
  const Eigen::Vector2d a = omega_ * omega_ * (x_ - out.zmp) + hand_force / p_.mass_kg;
  v_ += dt * a;
  x_ += dt * v_;
  out.com = x_;
  out.com_velocity = v_;
  for (int side = 0; side < 2; ++side) out.X_W_ankle[side] = calcAnkleTarget(side, t + dt);
  return out;
}

}  // namespace duet::human
