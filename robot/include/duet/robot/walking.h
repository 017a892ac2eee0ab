#pragma once
// The walking controller: footstep plan -> ZMP reference -> preview-controlled COM -> pelvis
// and foot poses -> analytic leg IK -> 12 leg joint commands, with a stabilizer in the loop
// (hand-wrench compensation, DCM feedback, and foot damping and foot force difference control
// after Kajita 2010).
// Runs at the walking period (5 ms, PAL's delta_T) inside the control tick.

#include <Eigen/Geometry>
#include <Simbody.h>

#include <array>
#include <vector>

#include "duet/robot/footsteps.h"
#include "duet/robot/preview_control.h"
#include "duet/robot/robot.h"

namespace duet::robot {

/// REEM-C's leg as the analytic IK sees it: three hip axes (z, x, y) meeting at the hip
/// point, knee (y), ankle pitch (y) and roll (x) meeting at the ankle point (docs/model.md §1, §8).
struct LegGeometry {
  std::array<Eigen::Vector3d, 2> p_BH;  ///< hip points in the base frame (left, right), m
  double thigh_m = 0.3, shank_m = 0.3;
  double ankle_height_m = 0.117;        ///< ankle point above the sole frame
  /// Reads the numbers off the assembled model at its zero pose.
  static LegGeometry fromRobot(const Robot& robot);
};

/// Leg joint angles [hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll] (rad) that
/// put the sole frame at X_WS given the pelvis at X_WB (Kajita et al., Introduction to
/// Humanoid Robotics, §2.5). Returns false when the sole is out of reach (the leg is then
/// straightened toward it).
bool solveLegIk(const LegGeometry& leg, int side, const Eigen::Isometry3d& X_WB,
                const Eigen::Isometry3d& X_WS, Eigen::Matrix<double, 6, 1>& q);

struct StabilizerParams {
  bool enabled = true;
  /// Hand-wrench compensation: the partner's wrench measured by the wrist F/T shifts the ZMP by
  /// (M_y, -M_x) / N (moment about the reference ZMP, N the ground's normal force); the preview
  /// plans on a reference shifted the other way, so the COM leans into the pull.
  double hand_wrench_time_constant_s = 1.0;   ///< low-pass of that shift
  double max_hand_wrench_shift_m = 0.06;      ///< clamp
  /// DCM feedback on the COM command: c_cmd = c_ref - k (xi - xi_ref), xi = c + cdot / omega.
  double dcm_gain = 0.2;
  double max_dcm_correction_m = 0.03;
  /// Foot damping control (Kajita 2010 eq. 14): d(theta)/dt = (tau_d - tau)/D - theta/T.
  double ankle_damping_N_m_s_per_rad = 100;  ///< D, hrpsys eefm_rot_damping_gain
  double ankle_time_constant_s = 1.5;        ///< T, hrpsys eefm_rot_time_const
  double max_ankle_offset_rad = 0.0;  ///< off (hrpsys: 10 deg); see docs/parameters.md
  double min_contact_force_N = 20;           ///< below this a foot is not in contact
  /// Foot force difference control (Kajita 2010 eq. 15-16): the reference ZMP distributed into
  /// per-foot vertical forces (calcLeftForceShare), and the feet's relative height dz driven by
  /// d(dz)/dt = ((f_Ld - f_Rd) - (f_L - f_R)) / D - dz / T; left foot -dz/2, right +dz/2.
  bool force_difference_control = false;  ///< off by default: see docs/parameters.md
  double force_difference_damping_N_s_per_m = 4e4;  ///< D; see docs/parameters.md
  double force_difference_time_constant_s = 1.5;    ///< T, hrpsys eefm_pos_time_const_support
  double max_force_difference_offset_m = 0.02;      ///< |dz| clamp
  /// Least desired force on a foot that is down and not about to lift: a swing foot that
  /// touches down early keeps this load instead of being pushed off again.
  double min_foot_force_N = 50;
  /// From lift-off until it carries min_foot_force_N, the swing foot's measured height error
  /// is integrated into dz with this time constant (hrpsys eefm_pos_time_const_swing 0.08 s).
  double swing_height_time_constant_s = 0.04;
};

/// Kajita 2010's ZMP distribution: the share alpha of the vertical force the left foot carries
/// for a desired ZMP p_d, from p_d's projection on the segment between the feet's ZMP points
/// (1 at the left point, 0 at the right, linear between, clamped). Left foot alpha F_z, right
/// (1 - alpha) F_z.
double calcLeftForceShare(const Eigen::Vector2d& p_d, const Eigen::Vector2d& p_left,
                          const Eigen::Vector2d& p_right);

/// The distribution with a least force per foot: f_L = clamp(alpha F, lo_L, F - lo_R) and
/// f_R = F - f_L while lo_L + lo_R <= F (F, lo >= 0, N), else alpha F and (1 - alpha) F.
std::array<double, 2> distributeFootForces(double alpha, double total_N,
                                           const std::array<double, 2>& min_N);

/// One explicit step dt of the foot force difference law for the relative foot height dz
/// (right above left, m): d(dz)/dt = (df_desired - df_measured) / D - dz / T, df = f_L - f_R
/// (N), then clamped to +-limit. Returns the new dz.
double stepForceDifferenceControl(double dz, double df_desired, double df_measured, double D,
                                  double T, double dt, double limit);

/// The lead that makes a prescribed servo (JointServo: qddot = w^2 (q_c - q) + 2 zeta w (qdot_c
/// - qdot)) track x exactly when commanded q_c = x + lead, qdot_c = d/dt q_c: its inverse is
/// 1 + (s^2 / w^2) / (1 + 2 zeta s / w), so lead is xddot / w^2 through a first-order low-pass
/// of time constant 2 zeta / w. One step T of that low-pass, exact for an acceleration linear
/// from a0 to a1 over the step; returns the new lead (units of x).
double stepServoLead(double lead, double a0, double a1, double w, double zeta, double T);

struct WalkingParams {
  GaitParams gait;
  StepLimits limits;
  PreviewParams preview;          ///< com_height_m is replaced at start-up by the model's
  double pelvis_height_m = 0.80;  ///< constant pelvis height over the ground while walking
  /// Servo-lag feed-forward: the feet and the pelvis are commanded at plan + lead, lead the
  /// planned acceleration through stepServoLead (the servo's exact inverse), so the joints
  /// track the plan instead of lagging it by acc / w^2 - 2 zeta jerk / w^3 + ... (the swing
  /// foot arrived 0.3-0.5 mm low and 40-55 ms early without it).
  bool servo_lead = true;
  /// Sole compliance feed-forward: the vertical contact stiffness of one sole (N/m; 4 corners
  /// x 5e5, coupling::GroundContactParams). Each foot is commanded f_d / k lower, f_d its share
  /// of the measured weight from the plan's ZMP reference (calcLeftForceShare), so the stance
  /// foot's sink (0.37 mm in single support) does not put the swing foot below the floor and
  /// it touches down with no load at its planned landing time. 0: off. Off by default for now:
  /// with 2e6 the 30-s box step's touch-down force falls from 368 to 95 N max and its landing
  /// error from 0.51 to 0.11 mm, but a lifting foot unloads ~40 ms earlier, which the trial
  /// tests' lift-off timing bounds (tests/test_trial.cpp, test_metrics.cpp) do not allow yet.
  double sole_stiffness_N_per_m = 0;
  /// Low-pass of the measured total sole force the feed-forward distributes (s).
  double weight_time_constant_s = 1.0;
  StabilizerParams stabilizer;
};

/// What the controller knows and commands at its latest update (world frame, m).
struct WalkingStatus {
  double t = 0;
  Eigen::Vector2d zmp_ref = Eigen::Vector2d::Zero();     ///< plan's reference
  Eigen::Vector2d zmp_model = Eigen::Vector2d::Zero();   ///< preview model's ZMP
  Eigen::Vector2d zmp_measured = Eigen::Vector2d::Zero();  ///< from the ankle F/T sensors
  Eigen::Vector2d hand_shift = Eigen::Vector2d::Zero();    ///< hand-wrench ZMP shift
  Eigen::Vector2d dcm_error = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_measured = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 2> ankle_offset{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<double, 2> contact_force_N{0, 0};
  std::array<double, 2> desired_force_N{0, 0};  ///< the ZMP distribution's f_z per foot
  double foot_height_difference_m = 0;          ///< force difference control's dz
  bool ik_ok = true;
};

class WalkingController {
 public:
  /// `s` is the standing start state (realized to Position): it fixes the COM height used by
  /// the preview gains and the arm posture held while walking.
  WalkingController(const Robot& robot, FootstepPlan plan, WalkingParams params,
                    const SimTK::State& s);

  /// One control tick (every sim.control_period_s, 2 ms): every params.preview.period_s
  /// recomputes the leg joint targets; every tick writes the interpolated leg commands and
  /// their velocity into q_c, qdot_c (encoder order; non-leg entries untouched).
  void update(const SimTK::State& s, const RobotSensors& sensors, std::vector<double>& q_c,
              std::vector<double>& qdot_c);

  const FootstepPlan& plan() const { return plan_; }
  /// Safety stop: no step starts after t; the step in progress finishes (FootstepPlan::stopAfter).
  void stopAfter(double t) { plan_.stopAfter(t); }
  const WalkingStatus& status() const { return status_; }
  const WalkingParams& params() const { return params_; }
  double comHeight() const { return params_.preview.com_height_m; }

  /// Measured ZMP (world) from the two ankle F/T readings, with each foot's vertical force.
  static Eigen::Vector2d calcMeasuredZmp(const Robot& robot, const SimTK::State& s,
                                         const RobotSensors& sensors, double min_force_N,
                                         std::array<double, 2>& fz);

 private:
  /// One walking period from grid time t (<= s's time, by less than a control tick): the
  /// targets for t + T.
  void replan(const SimTK::State& s, const RobotSensors& sensors, double t);
  // replan()'s steps.
  /// Steps the preview controllers on the ZMP reference p_now (m, world) and the next
  /// preview_steps periods', all shifted by -hand_shift_ against the partner's wrench.
  void stepPreview(const Eigen::Vector2d& p_now, double t);
  /// DCM feedback (m, world): -dcm_gain (xi - xi_ref), xi = c + c_dot / omega, each axis clamped
  /// to max_dcm_correction_m; pulls the COM command against the divergent component's error.
  /// Sets status_.dcm_error.
  Eigen::Vector2d calcDcmCorrection(const SimTK::State& s, const Eigen::Vector3d& com);
  /// Sole compliance feed-forward for the targets at t + T: each foot's share of the
  /// low-passed measured weight fz (N) from the plan's ZMP reference, over the sole stiffness.
  void updateSoleSink(const std::array<double, 2>& fz, double t);
  /// Pelvis target: upright, yaw between the feet, placed so the whole-body COM lands on
  /// com_cmd (m, world) at pelvis_height_m.
  Eigen::Isometry3d calcPelvisTarget(const Eigen::Vector2d& com_cmd, double t) const;
  /// Servo lead: the feet's from the plan's acceleration at t + T (0 on the ground), the
  /// pelvis's from the preview COM's.
  void updateServoLead(double t);
  /// Leg IK for the pelvis at X_WB_cmd and the feet at t + T into q_target_ (status_.ik_ok).
  void solveLegTargets(const Eigen::Isometry3d& X_WB_cmd, double t);
  void updateHandShift(const SimTK::State& s, const RobotSensors& sensors,
                       const Eigen::Vector2d& p_ref, double normal_force);
  void updateAnkleDamping(const RobotSensors& sensors, const std::array<double, 2>& fz, double T);
  void updateForceDifference(const SimTK::State& s, const Eigen::Vector2d& p_d, const std::array<double, 2>& fz,
                             double t, double T);
  Eigen::Isometry3d footTarget(int side, double t) const;

  const Robot& robot_;
  FootstepPlan plan_;
  WalkingParams params_;
  LegGeometry leg_;
  PreviewGains gains_;
  std::array<PreviewAxis, 2> axes_;
  std::array<int, 12> leg_index_{};  ///< encoder indices of the 12 leg joints (left 6, right 6)
  Eigen::Matrix<double, 12, 1> q_target_prev_, q_target_;
  /// The walking period's grid, t0 + k T: the targets are for grid times and the commands
  /// interpolate between them, whatever the control tick (T need not be a multiple of it).
  double t_next_update_ = 0, t_last_update_ = 0;
  Eigen::Vector2d hand_shift_ = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 2> ankle_offset_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double foot_dz_ = 0;  ///< force difference control: right foot above left, m
  std::array<double, 2> desired_fz_{0, 0};
  std::array<double, 2> sink_ff_{0, 0};  ///< sole compliance feed-forward per foot, m (>= 0)
  double weight_N_ = 0;                  ///< low-passed total sole force, N
  /// Servo-lag feed-forward: per foot (x, y, z) and pelvis (x, y), the lead and the planned
  /// acceleration it was last stepped with.
  std::array<Eigen::Vector3d, 2> foot_lead_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> foot_acc_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector2d pelvis_lead_ = Eigen::Vector2d::Zero(), pelvis_acc_ = Eigen::Vector2d::Zero();
  std::array<bool, 2> airborne_{false, false};  ///< left the ground in its step's swing
  std::array<bool, 2> landing_{false, false};   ///< in the air or landed, not yet loaded
  Eigen::Vector3d com_offset_B_ = Eigen::Vector3d::Zero();  ///< whole-body COM from the pelvis
  WalkingStatus status_;
  bool started_ = false;
};

}  // namespace duet::robot
