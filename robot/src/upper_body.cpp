#include "duet/robot/upper_body.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "duet/input_error.h"

namespace duet::robot {

namespace {


constexpr std::size_t kEncoderJoints = 30;
const char* const kAxis[6] = {"x", "y", "z", "rx", "ry", "rz"};

void requireAtLeast(const std::string& key, double v, double lo) {
  requireFinite(key, v);
  if (v < lo) failInput(key, formatNumber(v) + " must be >= " + formatNumber(lo));
}
void requirePositive(const std::string& key, double v) {
  requireFinite(key, v);
  if (v <= 0) failInput(key, formatNumber(v) + " must be > 0");
}
void requireFraction(const std::string& key, double v) {
  requireFinite(key, v);
  if (v < 0 || v > 1) failInput(key, formatNumber(v) + " must lie in [0, 1]");
}

/// "controller.<field>[<axis>]" for the 6-axis gains, "...[<joint>]" for the joint vectors.
std::string axisKey(const char* field, int i) {
  return std::string("controller.") + field + "[" + kAxis[i] + "]";
}
std::string jointKey(const char* field, int k) {
  return std::string("controller.") + field + "[" + upperBodyJointNames()[std::size_t(k)] + "]";
}

void checkEncoderSize(std::size_t n, const char* who) {
  if (n != kEncoderJoints)
    throw std::invalid_argument(std::string(who) + ": expected " + std::to_string(kEncoderJoints) +
                                " joints, got " + std::to_string(n));
}

}  // namespace

const std::array<const char*, kUpperBodyJoints>& upperBodyJointNames() {
  static const std::array<const char*, kUpperBodyJoints> names = {
      "torso_1_joint",     "torso_2_joint",     "arm_left_1_joint",  "arm_left_2_joint",
      "arm_left_3_joint",  "arm_left_4_joint",  "arm_left_5_joint",  "arm_left_6_joint",
      "arm_left_7_joint",  "arm_right_1_joint", "arm_right_2_joint", "arm_right_3_joint",
      "arm_right_4_joint", "arm_right_5_joint", "arm_right_6_joint", "arm_right_7_joint"};
  return names;
}

const std::array<int, kUpperBodyJoints>& upperBodyEncoderIndices() {
  // ReemcNames::joints(): 12 leg joints, torso 12-13, head 14-15, left arm 16-22, right 23-29.
  // Written out to keep this file free of Simbody; tests/test_upper_body.cpp checks it.
  static const std::array<int, kUpperBodyJoints> index = {12, 13, 16, 17, 18, 19, 20, 21,
                                                          22, 23, 24, 25, 26, 27, 28, 29};
  return index;
}

UpperBodyVector gatherUpperBody(const std::vector<double>& encoder) {
  checkEncoderSize(encoder.size(), "gatherUpperBody");
  UpperBodyVector v;
  for (int k = 0; k < kUpperBodyJoints; ++k)
    v[k] = encoder[std::size_t(upperBodyEncoderIndices()[std::size_t(k)])];
  return v;
}

void scatterUpperBody(const UpperBodyVector& v, std::vector<double>& encoder) {
  checkEncoderSize(encoder.size(), "scatterUpperBody");
  for (int k = 0; k < kUpperBodyJoints; ++k)
    encoder[std::size_t(upperBodyEncoderIndices()[std::size_t(k)])] = v[k];
}

// ---- parameters ---------------------------------------------------------------------------

UpperBodyParams UpperBodyParams::reemcDefaults() {
  UpperBodyParams p;
  // The study publishes no gains (method.md §5). Numbers quoted below are for the open
  // position (elbows at 90 deg): the hand is 0.23-0.5 m from the torso and shoulder axes, and
  // J J^T has eigenvalues <= 0.33 m^2 (linear block) and 2.7-3.3 (angular block).

  // G_T = 0.1 (1): with G_J^a = I (rad/s per N m), a partner's 10 N push on a 0.5 m lever is
  // 0.5 N m of virtual joint torque, about 0.5 rad/s (0.23 rad/s at the torso yaw and shoulder
  // for a forward push): the arm yields visibly, yet reaches the 1.5 rad/s limit only near
  // 30 N, far above the 5 N contact threshold. The same factor on the moments.
  p.G_T = Vector6d::Constant(0.1);
  // K_PT (N/m, N m/rad): HD's 0.05 m displacement (method.md §5) is a 2 N pull, about
  // 0.5 rad/s at the torso and shoulder: the new pose is reached well within the 1 s step
  // without saturating the joints. 10 N m/rad: a 0.1 rad orientation error gives ~1 rad/s.
  // Task-space rates K_PT x eig(J J^T) are at most 44 1/s, below the 60 rad/s servo.
  p.K_PT << 40, 40, 40, 10, 10, 10;
  // K_DT = K_PT x 0.05 s (N s/m, N m s/rad): with dX~ ~ J dq_c the task loop runs at
  // K_PT lambda / (1 + K_DT lambda), so damping lowers those rates to ~8 1/s (linear) and
  // at most 14 1/s: far from the servo bandwidth, still well above the 1 Hz step pattern.
  p.K_DT << 2, 2, 2, 0.5, 0.5, 0.5;
  // K_PJ = 15 N m/rad: with G_J^i = I a joint returns to q_d at 15 1/s (67 ms), fast enough
  // for TR's 0.1 rad torso cue within a step and 4x slower than the servo.
  p.K_PJ.setConstant(15.0);
  // K_DJ = 0.5 N m s/rad: a mild resistance to fast joint motion. With dq~ ~ dq_c the joint
  // loop runs at K_PJ / (1 + K_DJ) = 10 1/s; below 1 so that K_PJ sets the behaviour.
  p.K_DJ.setConstant(0.5);

  // Controller velocity limits: PAL's config/joint_limits.yaml (docs/model.md §2).
  p.velocity_limit.head<kTorsoJoints>().setConstant(1.0);
  p.velocity_limit.tail<kUpperBodyJoints - kTorsoJoints>().setConstant(1.5);
  // Position limits: the URDF's hard limits (docs/model.md §2), torso then left then right arm.
  constexpr double kArmLower[7] = {-0.7853981634, -0.2617993878, -2.3561944902, 0.0,
                                   -2.0943951024, -1.4137166941, -2.0943951024};
  constexpr double kArmUpper[7] = {3.1415926536, 2.0943951024, 2.7488935719, 2.2689280276,
                                   2.0943951024, 1.4137166941, 2.0943951024};
  p.lower.head<kTorsoJoints>() << -1.308996939, -0.2617993878;
  p.upper.head<kTorsoJoints>() << 1.308996939, 0.7853981634;
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < 7; ++j) {
      p.lower[kTorsoJoints + 7 * side + j] = kArmLower[j];
      p.upper[kTorsoJoints + 7 * side + j] = kArmUpper[j];
    }
  return p;
}

void UpperBodyParams::validate() const {
  requireAtLeast("controller.eps_force_N", eps_force_N, 0);
  requireAtLeast("controller.eps_moment_Nm", eps_moment_Nm, 0);
  requireAtLeast("controller.transition_s", transition_s, 0);
  requireFraction("controller.gji_min_torso", gji_min_torso);
  requireFraction("controller.gji_min_other", gji_min_other);
  requireAtLeast("controller.contact_force_N", contact_force_N, 0);
  requireAtLeast("controller.ft_tare_window_s", ft_tare_window_s, 0);
  requireAtLeast("controller.ft_tare_time_s", ft_tare_time_s, ft_tare_window_s);
  requireAtLeast("controller.ft_lowpass_hz", ft_lowpass_hz, 0);
  for (int i = 0; i < 6; ++i) {
    requireAtLeast(axisKey("G_T", i), G_T[i], 0);
    requireAtLeast(axisKey("K_PT", i), K_PT[i], 0);
    requireAtLeast(axisKey("K_DT", i), K_DT[i], 0);
  }
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    requireAtLeast(jointKey("K_PJ", k), K_PJ[k], 0);
    requireAtLeast(jointKey("K_DJ", k), K_DJ[k], 0);
    requirePositive(jointKey("velocity_limit", k), velocity_limit[k]);
    requireFinite(jointKey("lower", k), lower[k]);
    requireFinite(jointKey("upper", k), upper[k]);
    if (lower[k] > upper[k])
      failInput(jointKey("lower", k),
           formatNumber(lower[k]) + " must be <= " + jointKey("upper", k) + " " + formatNumber(upper[k]));
  }
}

// ---- the transition law -------------------------------------------------------------------

double transitionFraction(double elapsed_s, double transition_s) {
  if (transition_s <= 0) return elapsed_s >= 0 ? 1.0 : 0.0;
  const double tau = std::clamp(elapsed_s / transition_s, 0.0, 1.0);
  return tau * tau * (3.0 - 2.0 * tau);
}

double transitionRate(double elapsed_s, double transition_s) {
  if (transition_s <= 0 || elapsed_s <= 0 || elapsed_s >= transition_s) return 0.0;
  const double tau = elapsed_s / transition_s;
  return 6.0 * tau * (1.0 - tau) / transition_s;
}

// ---- GainRamp -----------------------------------------------------------------------------

GainRamp::GainRamp(double value, double transition_s)
    : start_(value), target_(value), transition_s_(transition_s) {
  requireAtLeast("controller.transition_s", transition_s, 0);
}

void GainRamp::setTarget(double target, double t) {
  if (target == target_) return;
  start_ = value(t);  // continuous in value: the new ramp leaves from where the old one is
  target_ = target;
  t0_ = t;
}

double GainRamp::value(double t) const {
  const double s = transitionFraction(t - t0_, transition_s_);
  return s >= 1.0 ? target_ : start_ + (target_ - start_) * s;  // settled: the target exactly
}

// ---- UpperBodyController ------------------------------------------------------------------

UpperBodyController::UpperBodyController(UpperBodyParams p, const UpperBodyVector& q_c0,
                                         double period_s)
    : p_(std::move(p)), period_s_(period_s), q_c_(q_c0), share_ramp_(1.0, p_.transition_s) {
  p_.validate();
  if (!(std::isfinite(period_s) && period_s > 0))
    throw std::invalid_argument("UpperBodyController: period_s = " + formatNumber(period_s) +
                                " s must be a positive finite number");
  for (int k = 0; k < kUpperBodyJoints; ++k)
    if (!std::isfinite(q_c0[k]) || q_c0[k] < p_.lower[k] || q_c0[k] > p_.upper[k])
      throw std::invalid_argument(std::string("UpperBodyController: q_c0[") +
                                  upperBodyJointNames()[std::size_t(k)] + "] = " + formatNumber(q_c0[k]) +
                                  " rad outside [" + formatNumber(p_.lower[k]) + ", " + formatNumber(p_.upper[k]) +
                                  "]");
  for (auto& hand : k_ramp_) hand.fill(GainRamp(1.0, p_.transition_s));
  gji_ramp_.fill(GainRamp(1.0, p_.transition_s));
}

void UpperBodyController::requireFiniteInputs(double t, const std::array<HandInput, 2>& hands,
                                              const UpperBodyVector& q_tilde,
                                              const UpperBodyVector& qdot_tilde) {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("UpperBodyController::step: " + what + " is not finite at t = " +
                                formatNumber(t) + " s");
  };
  if (!std::isfinite(t)) bad("t");
  const char* side[2] = {"left", "right"};
  for (std::size_t h = 0; h < 2; ++h) {
    const HandInput& in = hands[h];
    if (!in.F_m.allFinite() || !in.F_raw.allFinite()) bad(std::string(side[h]) + " F_m or F_raw");
    if (!(in.X_err.allFinite() && in.V_err.allFinite() && in.F_app.allFinite() &&
          in.F_app_goal.allFinite() && in.J.allFinite()))
      bad(std::string(side[h]) + " hand input (X_err, V_err, F_app, F_app_goal or J)");
  }
  if (!q_tilde.allFinite() || !qdot_tilde.allFinite()) bad("q_tilde or qdot_tilde");
}

bool UpperBodyController::aboveEps(const Vector6d& F_m) const {
  return F_m.head<3>().norm() >= p_.eps_force_N || F_m.tail<3>().norm() >= p_.eps_moment_Nm;
}

void UpperBodyController::updateHand(int h, const HandInput& in, double t) {
  HandStatus& s = status_.hand[std::size_t(h)];
  for (int i = 0; i < 6; ++i) {
    // Impedance is released while admittance is in charge (contact) and on the axes the
    // applied wrench drives (the cue's, F_app_goal), so that neither is fought by the pull
    // back to X_d.
    const bool release = s.above_eps || in.F_app_goal[i] != 0.0;
    GainRamp& ramp = k_ramp_[std::size_t(h)][std::size_t(i)];
    ramp.setTarget(release ? 0.0 : 1.0, t);
    s.K_scale[i] = ramp.value(t);
  }
  s.F_adm = p_.G_T.cwiseProduct(in.F_m);
  s.F_imp = -s.K_scale.cwiseProduct(p_.K_PT).cwiseProduct(in.X_err) -
            s.K_scale.cwiseProduct(p_.K_DT).cwiseProduct(in.V_err);
  s.F_d = s.F_adm + s.F_imp + in.F_app;
}

UpperBodyVector UpperBodyController::projectWrenches(const std::array<HandInput, 2>& hands,
                                                     double t) {
  UpperBodyVector tau = UpperBodyVector::Zero();
  status_.n_contact = 0;
  for (std::size_t h = 0; h < 2; ++h) {
    tau += hands[h].J.transpose() * status_.hand[h].F_d;
    if (status_.hand[h].in_contact) ++status_.n_contact;
  }
  // 1/n_h shares the task between the hands in contact (class comment).
  share_ramp_.setTarget(1.0 / std::max(1, status_.n_contact), t);
  status_.share = share_ramp_.value(t);
  return status_.share * tau;
}

void UpperBodyController::updateJointGains(bool any_above, double t) {
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    const double low = k < kTorsoJoints ? p_.gji_min_torso : p_.gji_min_other;
    GainRamp& ramp = gji_ramp_[std::size_t(k)];
    ramp.setTarget(any_above ? low : 1.0, t);
    status_.G_Ji[k] = ramp.value(t);
  }
}

void UpperBodyController::integrate(const UpperBodyVector& dq) {
  for (int k = 0; k < kUpperBodyJoints; ++k) {
    double v = std::clamp(dq[k], -p_.velocity_limit[k], p_.velocity_limit[k]);
    double q = q_c_[k] + v * period_s_;
    if (q > p_.upper[k] || q < p_.lower[k]) {
      // Stop at the limit; the velocity feed-forward must agree with where q_c went.
      q = std::clamp(q, p_.lower[k], p_.upper[k]);
      v = (q - q_c_[k]) / period_s_;
    }
    q_c_[k] = q;
    dq_c_[k] = v;
  }
}

const UpperBodyVector& UpperBodyController::step(double t, const std::array<HandInput, 2>& hands,
                                                 const UpperBodyVector& q_tilde,
                                                 const UpperBodyVector& qdot_tilde) {
  requireFiniteInputs(t, hands, q_tilde, qdot_tilde);
  status_.t = t;
  bool any_above = false;
  for (std::size_t h = 0; h < 2; ++h) {
    status_.hand[h].above_eps = aboveEps(hands[h].F_m);
    status_.hand[h].in_contact = hands[h].F_raw.head<3>().norm() >= p_.contact_force_N;
    any_above = any_above || status_.hand[h].above_eps;
  }
  for (int h = 0; h < 2; ++h) updateHand(h, hands[std::size_t(h)], t);
  status_.tau_adm = projectWrenches(hands, t);
  status_.tau_imp = -p_.K_PJ.cwiseProduct(q_tilde) - p_.K_DJ.cwiseProduct(qdot_tilde);
  updateJointGains(any_above, t);
  integrate(status_.tau_adm + status_.G_Ji.cwiseProduct(status_.tau_imp));  // G_J^a = I
  return q_c_;
}

}  // namespace duet::robot
