#pragma once
// The follower's balance and stepping: a linear inverted pendulum (LIPM) whose horizontal COM
// dynamics include the forces the partner exerts on the hands,
//     xddot = w^2 (x - p) + F_hands / m,     w = sqrt(g / z_c),
// stabilised by divergent-component-of-motion (DCM, xi = x + xdot / w) feedback on a ZMP plan:
//     p = p_ref + (1 + k / w) (xi - xi_ref),  clipped to the support polygon,
// so a constant pull F shifts the DCM by F / (m w k) (tested) and a stronger one makes the
// follower step after it. xi_ref is the plan's DCM, computed backward from the future ZMP
// (Englsberger et al. 2015). The COM reference x drives the full-body model through leg
// inverse kinematics (follower.h). World frame W; SI units.

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <vector>

namespace duet::human {

/// Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain); fewer than three
/// points come back as given.
std::vector<Eigen::Vector2d> calcConvexHull(std::vector<Eigen::Vector2d> points);

struct BalanceParams {
  double com_height_m = 0.9;        ///< z_c; set from the body's COM in the walking posture
  double mass_kg = 65;
  double dcm_gain_per_s = 3.0;      ///< k: DCM error decays as exp(-k t)
  double weight_shift_s = 0.25;     ///< ZMP moves to the stance foot before lift-off
  double swing_s = 0.5;             ///< single support
  double double_support_s = 0.2;    ///< ZMP moves back between the feet after landing
  double step_height_m = 0.04;      ///< swing-foot clearance
  double support_margin_m = 0.01;   ///< ZMP command kept this far inside the soles
  double preview_s = 2.0;           ///< ZMP plan horizon for the DCM reference
  double retarget_until = 0.5;      ///< fraction of the swing after which the target is fixed
  /// The pendulum state is pulled towards the measured COM at this rate (1/s), so that the
  /// DCM feedback acts on the body's own motion, not only on the model's.
  double measured_blend_per_s = 0.0;  ///< off by default: 5 and 20 1/s made falls more frequent
};

/// A foot on the ground: its ankle frame's horizontal position and yaw (W), and its sole.
struct FootPose {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< ankle (foot frame origin), m
  double yaw = 0;                               ///< rad
};

/// The sole rectangle in the foot frame (x toe-ward): centre (x, y) and full sizes.
struct SoleShape {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size{0.25, 0.09};
  double ankle_height_m = 0.07;  ///< ankle above the sole
};

class BalanceController {
 public:
  BalanceController(BalanceParams p, SoleShape sole, std::array<FootPose, 2> feet,
                    const Eigen::Vector2d& com);

  const BalanceParams& params() const { return p_; }
  /// One step's duration, weight shift to the end of double support, s.
  double stepDuration() const { return p_.weight_shift_s + p_.swing_s + p_.double_support_s; }
  double omega() const { return omega_; }
  /// No step under way: a new one may start.
  bool isStanding(double t) const { return !step_ || t >= step_->t_done; }
  /// Starts a step of `foot` (0 left, 1 right) to `target` (ankle pose in W) at t: weight
  /// shift, swing, landing. Ignored unless isStanding(t).
  void startStep(int foot, const FootPose& target, double t);
  /// Changes the step under way to `foot` and `target` while its foot is still down (before
  /// lift-off): the weight shift starts again at t from where the ZMP is, towards the new
  /// stance foot. @return whether it was taken (false once the foot has lifted, or standing).
  bool changeStep(int foot, const FootPose& target, double t);
  /// Whether the step under way has lifted its foot (false when standing).
  bool hasLifted() const { return step_ && step_->lifted; }
  /// Moves the landing target while the swing is early enough (params().retarget_until). In
  /// swing the path keeps its timing and its aim moves smoothly to the new target by the
  /// landing: position and velocity stay continuous.
  /// @return whether it was taken.
  bool retarget(const FootPose& target, double t);

  struct Output {
    Eigen::Vector2d com = Eigen::Vector2d::Zero();  ///< COM reference (W), m
    Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();
    Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  ///< commanded ZMP, after clipping
    Eigen::Vector2d dcm = Eigen::Vector2d::Zero(), dcm_ref = Eigen::Vector2d::Zero();
    std::array<Eigen::Isometry3d, 2> X_W_ankle;     ///< ankle frame targets
    std::array<bool, 2> swinging{false, false};
    bool liftoff = false, landing = false;          ///< happened in this update
    int foot = -1;                                  ///< the foot of those events
  };
  /// Advances the pendulum by dt with the horizontal hand force (sum over both hands, N, W),
  /// after blending in the measured COM position and velocity (W) when given.
  Output update(double t, double dt, const Eigen::Vector2d& hand_force,
                const Eigen::Vector2d* com_measured = nullptr, const Eigen::Vector2d* com_velocity_measured = nullptr);

  const std::array<FootPose, 2>& feet() const { return feet_; }
  /// The ZMP plan at t (piecewise linear through the knots; constant outside).
  Eigen::Vector2d calcZmpReference(double t) const;
  /// The plan's DCM at t, backward from the ZMP plan over params().preview_s.
  Eigen::Vector2d calcDcmReference(double t) const;
  /// The support polygon's vertices (W, counter-clockwise), shrunk by the margin.
  std::vector<Eigen::Vector2d> calcSupportPolygon(bool left_down, bool right_down) const;
  Eigen::Vector2d calcSoleCenter(const FootPose& f) const;

 private:
  struct Step {
    int foot;
    FootPose from, to;
    double t_start, t_lift, t_land, t_done;
    bool lifted = false, landed = false;
    /// What the swing aims at: `to`, or, after the target moved in swing at t_aim, a pose
    /// that goes smoothly from `aim_from` (the aim then) to `to` by the landing.
    FootPose aim_from;
    double t_aim = 0;
  };
  /// The swing's aim at t (calcSwingPose's end point).
  FootPose calcAim(const Step& s, double t) const;
  /// The swing foot's horizontal pose at t: the quintic from `from` at lift-off towards the aim.
  FootPose calcSwingPose(const Step& s, double t) const;
  struct Knot {
    double t;
    Eigen::Vector2d p;
  };
  Eigen::Isometry3d calcAnkleTarget(int foot, double t) const;
  void planZmp(double t);

  BalanceParams p_;
  SoleShape sole_;
  double omega_;
  std::array<FootPose, 2> feet_;
  std::optional<Step> step_;
  std::vector<Knot> knots_;
  Eigen::Vector2d x_, v_;
};

}  // namespace duet::human
