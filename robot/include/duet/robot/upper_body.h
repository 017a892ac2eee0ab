#pragma once
// The upper-body controller of method.md §3: per hand, a task-space virtual wrench
// (admittance + impedance + applied), projected through the hand Jacobians into joint space
// and integrated into position commands for the 16 torso and arm joints.
// Pure math (Eigen): the caller supplies measured wrenches, pose errors and Jacobians, all in
// the base frame (pelvis, base_link: x forward, y left, z up). No Simbody inside.

#include <Eigen/Dense>

#include <array>
#include <vector>

namespace duet::robot {

/// Wrench [fx fy fz mx my mz] (N, N m) or pose/twist error [x y z rx ry rz] (m, rad; m/s, rad/s).
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// Torso yaw, torso pitch, 7 left-arm joints, 7 right-arm joints (upperBodyJointNames()).
constexpr int kUpperBodyJoints = 16;
constexpr int kTorsoJoints = 2;  ///< the first entries of an UpperBodyVector
using UpperBodyVector = Eigen::Matrix<double, kUpperBodyJoints, 1>;
/// Hand Jacobian over the upper-body joints, base frame, rows [linear (m/rad); angular (rad/rad)].
using HandJacobian = Eigen::Matrix<double, 6, kUpperBodyJoints>;

/// Joint names in UpperBodyVector order.
const std::array<const char*, kUpperBodyJoints>& upperBodyJointNames();
/// Index of each upper-body joint in the 30-joint encoder order (ReemcNames::joints()).
const std::array<int, kUpperBodyJoints>& upperBodyEncoderIndices();
/// The upper-body entries of an encoder-order vector. @throws std::invalid_argument unless it
/// has 30 entries.
UpperBodyVector gatherUpperBody(const std::vector<double>& encoder);
/// Writes `v` into the upper-body entries of `encoder`, leaving the others.
/// @throws std::invalid_argument unless `encoder` has 30 entries.
void scatterUpperBody(const UpperBodyVector& v, std::vector<double>& encoder);

/// Parameters of the upper-body controller. Scalars default to the study's values
/// (method.md §5, config keys in interfaces.md); vectors default to zero, which validate()
/// rejects for the limits: start from reemcDefaults().
struct UpperBodyParams {
  double eps_force_N = 5.0;     ///< controller.eps_force_N: contact threshold on |f_m| (N)
  double eps_moment_Nm = 1.5;   ///< controller.eps_moment_Nm: threshold on |m_m| (N m)
  double transition_s = 0.5;    ///< controller.transition_s: t_t of every gain change (s); 0 = step
  double gji_min_torso = 0.6;   ///< controller.gji_min_torso: G_J^i diagonal in contact, torso (1)
  double gji_min_other = 0.0;   ///< controller.gji_min_other: the same for the 14 arm joints (1)
  /// controller.contact_force_N: a hand whose untared wrist force |f| is at least this is in
  /// contact and counts in n_h (N). Above the F/T's noise, below the lightest resting hand.
  double contact_force_N = 1.0;
  /// controller.ft_tare_time_s, controller.ft_tare_window_s: the wrist F/T readings are
  /// averaged over the window ending at this time (s) and that bias is taken off every later
  /// reading, so F_m is the partner's wrench change from the settled hold (the resting
  /// forearms' weight and the hold's push are not a push to yield to). Window 0: no tare.
  double ft_tare_time_s = 1.5;
  double ft_tare_window_s = 0.3;
  /// controller.ft_lowpass_hz: cutoff (Hz) of the first-order low-pass on the wrist wrenches
  /// before the tare and the laws; 0 = unfiltered. An admittance loop closed through a stiff
  /// contact oscillates unless the force signal is filtered (docs/parameters.md).
  double ft_lowpass_hz = 10.0;

  Vector6d G_T = Vector6d::Zero();   ///< admittance gain, diagonal (1: wrench to virtual wrench)
  Vector6d K_PT = Vector6d::Zero();  ///< task stiffness, diagonal (N/m, N m/rad)
  Vector6d K_DT = Vector6d::Zero();  ///< task damping, diagonal (N s/m, N m s/rad)
  UpperBodyVector K_PJ = UpperBodyVector::Zero();  ///< joint stiffness (N m/rad)
  UpperBodyVector K_DJ = UpperBodyVector::Zero();  ///< joint damping (N m s/rad)
  UpperBodyVector velocity_limit = UpperBodyVector::Zero();  ///< |dq_c| bound (rad/s)
  UpperBodyVector lower = UpperBodyVector::Zero();           ///< q_c bounds (rad)
  UpperBodyVector upper = UpperBodyVector::Zero();

  /// REEM-C: URDF position limits, PAL's controller velocity limits (docs/model.md §2) and
  /// duet's gains (justified in upper_body.cpp; tabulated in docs/parameters.md).
  static UpperBodyParams reemcDefaults();
  /// @throws duet::InputError, one line naming the key, e.g.
  /// "controller.eps_force_N: -1 must be >= 0" or "controller.K_PT[rz]: nan is not a finite number".
  void validate() const;
};

/// The transition law of every gradual change (method.md §3, "no step changes"): the fraction
/// of the way from the old value to the new one at `elapsed_s` (s) after the change, the
/// smoothstep s(tau) = 3 tau^2 - 2 tau^3 with tau = elapsed_s / transition_s clamped to [0, 1]
/// (zero slope at both ends, s(1/2) = 1/2). transition_s = 0 is a step: 0 before the change,
/// 1 from it on. GainRamp and the upper-body targets (TargetRamp) both move along it.
double transitionFraction(double elapsed_s, double transition_s);
/// d/dt of transitionFraction (1/s): 6 tau (1 - tau) / transition_s inside the transition, 0
/// outside it and for a step. Peak 1.5 / transition_s at tau = 1/2.
double transitionRate(double elapsed_s, double transition_s);

/// One gain's gradual change. When the target changes, the value moves from its current value
/// to the new target along the smoothstep s(tau) = 3 tau^2 - 2 tau^3, tau = (t - t0) / t_t
/// clamped to [0, 1]: start at t0, the midpoint at t0 + t_t/2, the target from t0 + t_t on.
/// Continuous in value; a retarget mid-ramp restarts from the current value.
class GainRamp {
 public:
  /// Settled at `value`. @throws duet::InputError if transition_s is negative or not finite
  /// ("controller.transition_s: ...").
  explicit GainRamp(double value = 1.0, double transition_s = 0.5);
  /// Asks for `target` from time t (s). A different target restarts the ramp at t from
  /// value(t); the current target leaves the ramp running.
  void setTarget(double target, double t);
  /// The value at time t (s); before the latest restart it is that ramp's start.
  double value(double t) const;
  double target() const { return target_; }
  bool settled(double t) const { return t >= t0_ + transition_s_; }

 private:
  double start_, target_;
  double t0_ = 0;
  double transition_s_;
};

/// One hand's inputs for a tick. Wrenches act at the hand point of J (the palm frame origin),
/// moments about that point; every vector is in the base frame.
struct HandInput {
  Vector6d F_raw = Vector6d::Zero();   ///< the wrist wrench before the tare (N, N m): contact
  Vector6d F_m = Vector6d::Zero();     ///< measured wrench (N, N m), from the wrist F/T, tared
  Vector6d X_err = Vector6d::Zero();   ///< X - X_d: [p - p_d (m); rotation vector of R R_d^T (rad)]
  Vector6d V_err = Vector6d::Zero();   ///< Xdot - Xdot_d: [v - v_d (m/s); w - w_d (rad/s)]
  Vector6d F_app = Vector6d::Zero();   ///< actively applied wrench, the HW cue (N, N m)
  /// The wrench the cue asks for, which F_app moves to over t_t (TargetRamp); equal to F_app
  /// when F_app is held. Its non-zero axes are the ones "where F^app is non-zero" (method.md
  /// §3) and release the impedance: the gains start back when the cue ends, together with
  /// F_app's own transition, not t_t later when F_app reaches zero.
  Vector6d F_app_goal = Vector6d::Zero();
  HandJacobian J = HandJacobian::Zero();
};

/// One hand's share of the latest tick (base frame).
struct HandStatus {
  Vector6d F_adm = Vector6d::Zero();    ///< G_T F_m (N, N m)
  Vector6d F_imp = Vector6d::Zero();    ///< -K_PT X~ - K_DT dX~ with the current scale
  Vector6d F_d = Vector6d::Zero();      ///< F_adm + F_imp + F_app
  Vector6d K_scale = Vector6d::Ones();  ///< current factor on K_PT and K_DT per axis (1)
  /// |f_m| >= eps_force_N or |m_m| >= eps_moment_Nm: admittance in charge (method.md §3's test
  /// for the impedance release and G_J^i).
  bool above_eps = false;
  bool in_contact = false;  ///< |f_raw| >= contact_force_N: counts in n_h
};

/// What the controller computed at its latest tick.
struct UpperBodyStatus {
  double t = 0;                                     ///< s
  std::array<HandStatus, 2> hand;                   ///< left, right (ReemcNames::hand order)
  int n_contact = 0;                                ///< hands in_contact (0, 1, 2)
  /// The factor 1/n_h on sum J^T F_d, ramped over t_t to 1/max(1, n_contact) (1).
  double share = 1.0;
  UpperBodyVector tau_adm = UpperBodyVector::Zero();  ///< share * sum_i J_i^T F_i^d (N m)
  UpperBodyVector tau_imp = UpperBodyVector::Zero();  ///< -K_PJ q~ - K_DJ dq~ (N m)
  UpperBodyVector G_Ji = UpperBodyVector::Ones();     ///< current diagonal of G_J^i (rad/s per N m)
};

/// The hierarchical upper-body controller (method.md §3). Hands are indexed 0 = left,
/// 1 = right. Gains start settled (K scale 1, G_J^i = I, 1/n_h = 1), as for hands not yet
/// touched.
///
/// n_h, "the number of hands in contact", is decided from the untared wrist forces: a hand
/// touches when |f_raw| >= contact_force_N. With n_h at least 1,
///     tau_adm = (1 / max(1, n_contact)) * sum over both hands of J_i^T F_i^d.
/// Both hands enter the sum (a hand out of contact still has its impedance to X_d and any
/// applied wrench); the division shares the task between the hands a partner holds. The
/// factor changes over t_t, like every gain (method.md §3). The tared F_m, by contrast, is the
/// change from the settled hold: its eps test (above_eps) says whether a hand is pushed beyond
/// the hold, which releases the impedance and lowers G_J^i. docs/parameters.md.
class UpperBodyController {
 public:
  /// `period_s`: the control period (s) at which step() is called, the integration step of q_c;
  /// the simulation that ticks the controller supplies it (SimulationParams::control_period_s).
  /// @throws duet::InputError from p.validate(); std::invalid_argument if period_s is not a
  /// positive finite number, or q_c0 (rad) is not finite or lies outside [p.lower, p.upper].
  UpperBodyController(UpperBodyParams p, const UpperBodyVector& q_c0, double period_s);

  /// One tick at time t (s), to be called once per period_s (t drives the gain ramps, period_s
  /// the integration q_c += period_s * dq_c). q_tilde = q - q_d (rad), qdot_tilde = qdot -
  /// qdot_d (rad/s). Returns q_c (rad), clamped; dqCommand() is the matching dq_c (rad/s).
  /// @throws std::invalid_argument if t, q_tilde, qdot_tilde or a hand's input is not finite;
  /// the controller is then left unchanged.
  const UpperBodyVector& step(double t, const std::array<HandInput, 2>& hands,
                              const UpperBodyVector& q_tilde, const UpperBodyVector& qdot_tilde);

  const UpperBodyVector& qCommand() const { return q_c_; }    ///< rad
  const UpperBodyVector& dqCommand() const { return dq_c_; }  ///< rad/s
  const UpperBodyStatus& status() const { return status_; }
  const UpperBodyParams& params() const { return p_; }
  double period() const { return period_s_; }  ///< s

 private:
  static void requireFiniteInputs(double t, const std::array<HandInput, 2>& hands,
                                  const UpperBodyVector& q_tilde, const UpperBodyVector& qdot_tilde);
  bool aboveEps(const Vector6d& F_m) const;
  void updateHand(int h, const HandInput& in, double t);
  UpperBodyVector projectWrenches(const std::array<HandInput, 2>& hands, double t);
  void updateJointGains(bool any_above, double t);
  void integrate(const UpperBodyVector& dq);

  UpperBodyParams p_;
  double period_s_;
  UpperBodyVector q_c_, dq_c_ = UpperBodyVector::Zero();
  std::array<std::array<GainRamp, 6>, 2> k_ramp_;     ///< per hand and axis
  std::array<GainRamp, kUpperBodyJoints> gji_ramp_;  ///< per joint
  GainRamp share_ramp_;                              ///< 1/n_h
  UpperBodyStatus status_;
};

}  // namespace duet::robot
