#pragma once
// Footstep plans: the box-step table (one data table, looping) and general footstep input,
// their timing, and the ZMP reference and swing-foot trajectory that follow from them.
// World frame: x forward from the robot's start, y left, z up; the robot starts at the origin
// facing +x with its ankles at y = +-hip_spacing.

#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace duet::robot {

enum class Foot { Left = 0, Right = 1 };
const char* toString(Foot f);

/// One row of the box step's leader table (docs/method.md §2) (plus the phrase the robot says for SD).
struct BoxStepRow {
  int step;                    ///< 1..6
  const char* count_word;      ///< "one" .. "six"
  Foot foot;                   ///< the robot's stepping foot (its hand on that side cues)
  double dx, dy;               ///< displacement of that foot, m, world
  const char* kind;            ///< "forward", "diagonal fwd-right", ...
  int dir_x, dir_y;            ///< cue direction components (-1, 0, +1) in the base frame
  const char* follower_phrase; ///< what the robot says for SD (the follower's mirrored step)
};
/// The box step, steps 1..6 (box_step.md: 0.13 m forward/backward, 0.145 m left/right).
const std::array<BoxStepRow, 6>& boxStepTable();

/// A step command: which foot moves, and by how much (world, m, rad).
struct StepCommand {
  Foot foot = Foot::Left;
  double dx = 0, dy = 0, dyaw = 0;
  double pause_s = 0;  ///< standing (both feet down) after the previous landing before this step
};

struct GaitParams {
  double step_s = 1.0;              ///< one step per second (the study)
  double double_support_s = 0.3;    ///< of each step, before lift-off (documented choice)
  double start_hold_s = 1.6;        ///< standing before the first step (>= preview horizon)
  double end_hold_s = 1.6;          ///< standing after the last step
  double swing_height_m = 0.03;     ///< PAL's swing_foot_z (docs/model.md §9)
  /// Where the ZMP reference sits on a stance foot, from its sole origin in its own frame: the
  /// centre of the 0.210 x 0.14 m contact box (reemc.urdf): 0.025 m forward, 0.010 m outward
  /// (+y for the left foot, -y for the right).
  double zmp_forward_m = 0.025;
  double zmp_outward_m = 0.010;
};

/// Limits a plan must respect; violations are InputErrors raised before any simulation.
struct StepLimits {
  double max_step_length_m = 0.25;     ///< |(dx, dy)| of one step
  double min_foot_separation_m = 0.10; ///< ankle lateral distance, in the stance foot's frame
  double max_yaw_rad = 0.35;           ///< |dyaw| of one step, and the feet's relative yaw
  double min_step_s = 0.3;
};

/// A foot's planar pose on the ground: position of the sole frame origin and yaw.
struct FootPose {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double yaw = 0;
};

/// Foot f's ZMP point in the world (m): its sole origin plus GaitParams' (zmp_forward_m,
/// +-zmp_outward_m) turned by the foot's yaw.
Eigen::Vector2d calcFootZmpPoint(const FootPose& p, Foot f, const GaitParams& g);

/// One planned step with its times (s, absolute).
struct PlannedStep {
  int index = 0;           ///< 0-based in the plan
  Foot foot = Foot::Left;
  FootPose from, to;       ///< the moving foot before and after
  double t_start = 0;      ///< double support begins (ZMP starts moving to the stance foot)
  double t_liftoff = 0;
  double t_landing = 0;    ///< = t_start + step_s
  int box_step = 0;        ///< 1..6 for box-step plans, 0 otherwise
};

/// Lateral offset of each foot (sole frame) from the midline when standing, m: REEM-C's hip
/// joints and, with straight legs, its sole frames sit at y = +-0.075 m in the base frame
/// (robot/models/reemc.urdf; checked by test_model_facts). Walks start from feet at (0, +-this).
constexpr double kHipHalfSpacing_m = 0.075;

class FootstepPlan {
 public:
  /// @throws duet::InputError (names the step and the limit) for an infeasible plan.
  FootstepPlan(const FootPose& left0, const FootPose& right0, const std::vector<StepCommand>& steps,
               const GaitParams& gait = {}, const StepLimits& limits = {});
  /// The box step looped for `num_steps` steps, from feet at (0, +-hip_spacing). `pauses_s[k]`
  /// (optional, one per step) is step k's StepCommand::pause_s.
  static FootstepPlan boxStep(int num_steps, double hip_spacing_m = kHipHalfSpacing_m,
                              const GaitParams& gait = {}, const StepLimits& limits = {},
                              const std::vector<double>& pauses_s = {});

  const std::vector<PlannedStep>& steps() const { return steps_; }
  /// Drops every step that has not started by time t (s): the step in progress finishes and
  /// the robot then stands (a safety stop). Returns how many steps remain.
  std::size_t stopAfter(double t);
  const GaitParams& gait() const { return gait_; }
  double endTime() const;  ///< last landing + end hold

  /// Feet poses at time t (the swing foot at its landing target once t >= t_landing).
  FootPose footAt(Foot f, double t) const;
  /// The step in progress at t (its t_start <= t < t_landing), or nullptr.
  const PlannedStep* stepAt(double t) const;
  /// ZMP reference at t: the midpoint of the two feet's ZMP points (GaitParams) while holding;
  /// during a step's double support it moves (smoothstep in time) from the previous support
  /// point to the stance foot's ZMP point, stays there through single support, and after the
  /// last landing moves back to the midpoint during the first double_support_s. m, world.
  Eigen::Vector2d zmpReference(double t) const;
  /// Swing foot sole-frame position (x, y, z) and yaw at t for the step in progress, with
  /// tau = (t - t_liftoff) / (t_landing - t_liftoff) clamped to [0, 1]: x, y and yaw follow the
  /// minimum-jerk quintic 10 tau^3 - 15 tau^4 + 6 tau^5 from `from` to `to` (exactly `to` at
  /// tau = 1); z = swing_height * 64 tau^3 (1 - tau)^3 (peak swing_height at tau = 1/2). All
  /// have zero velocity and acceleration at lift-off and landing; the sole stays flat.
  Eigen::Vector3d swingPosition(const PlannedStep& s, double t) const;
  double swingYaw(const PlannedStep& s, double t) const;

 private:
  FootPose initial_[2];
  std::vector<PlannedStep> steps_;
  GaitParams gait_;
  /// zmpReference's fixed points, found once (the preview asks for hundreds of samples a
  /// tick): the midpoint of the feet's ZMP points before step k (k = 0..n), and the stance
  /// foot's ZMP point during step k (k = 0..n-1). Steps only ever drop from the end, which
  /// leaves the earlier entries as they are.
  std::vector<Eigen::Vector2d> midpoint_zmp_, support_zmp_;
  void findZmpPoints();
};

}  // namespace duet::robot
