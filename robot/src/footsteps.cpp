#include "duet/robot/footsteps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <utility>

#include "duet/input_error.h"

namespace duet::robot {

namespace {

// The box step of docs/method.md §2, in one place. Columns: step, count word, the robot's
// stepping foot, its world displacement (dx, dy) m, kind, the cue direction (HW force / HD offset
// direction, base frame), and the SD phrase.
//
// SD phrase = the follower's step in the follower's own frame (box_step.md, follower table, last
// column). The follower faces the robot (-x), moves the opposite foot by the same world
// displacement, so the phrase is the robot's step with forward/backward AND left/right swapped:
// world +x is the follower's backward, world -y (the robot's right) is the follower's left.
constexpr std::array<BoxStepRow, 6> kBoxStep{{
    {1, "one", Foot::Left, +0.13, 0.0, "forward", +1, 0, "Step back"},
    {2, "two", Foot::Right, +0.13, -0.145, "diagonal fwd-right", +1, -1, "Step back and left"},
    {3, "three", Foot::Left, 0.0, -0.145, "side right (close)", 0, -1, "Step left"},
    {4, "four", Foot::Right, -0.13, 0.0, "backward", -1, 0, "Step forward"},
    {5, "five", Foot::Left, -0.13, +0.145, "diagonal back-left", -1, +1, "Step forward and right"},
    {6, "six", Foot::Right, 0.0, +0.145, "side left (close)", 0, +1, "Step right"},
}};

Foot other(Foot f) { return f == Foot::Left ? Foot::Right : Foot::Left; }
int idx(Foot f) { return static_cast<int>(f); }

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string stepName(int k, Foot f) {
  return "step " + std::to_string(k + 1) + " (" + toString(f) + " foot)";
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const FootPose& p) { return p.p.allFinite() && std::isfinite(p.yaw); }

/// Smallest signed angle a - b, in (-pi, pi].
double angleDiff(double a, double b) { return std::atan2(std::sin(a - b), std::cos(a - b)); }

/// Lateral position of `p` in the frame of foot pose `ref` (its +y axis).
double lateralIn(const FootPose& ref, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - ref.p;
  return -std::sin(ref.yaw) * d.x() + std::cos(ref.yaw) * d.y();
}

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }
double smoothstep(double tau) { return tau * tau * (3.0 - 2.0 * tau); }
/// 10 tau^3 - 15 tau^4 + 6 tau^5, evaluated from the nearer end (it is point-symmetric about
/// (1/2, 1/2)) so that it is exactly 0 and 1 at the ends and resolves tiny motions near both.
double minimumJerk(double tau) {
  auto poly = [](double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); };
  return tau <= 0.5 ? poly(tau) : 1.0 - poly(1.0 - tau);
}

Eigen::Vector2d blend(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double s) {
  return (1.0 - s) * a + s * b;
}

void validateGaitAndLimits(const GaitParams& g, const StepLimits& l, const std::string& who) {
  auto fail = [&](const std::string& what) { throw InputError(who + ": " + what); };
  const std::pair<const char*, double> all[] = {
      {"walking.step_s", g.step_s},
      {"walking.double_support_s", g.double_support_s},
      {"walking.start_hold_s", g.start_hold_s},
      {"walking.end_hold_s", g.end_hold_s},
      {"walking.swing_height_m", g.swing_height_m},
      {"walking.zmp_forward_m", g.zmp_forward_m},
      {"walking.zmp_outward_m", g.zmp_outward_m},
      {"walking.max_step_length_m", l.max_step_length_m},
      {"walking.min_foot_separation_m", l.min_foot_separation_m},
      {"walking.max_yaw_rad", l.max_yaw_rad},
      {"walking.min_step_s", l.min_step_s}};
  for (const auto& [key, v] : all)
    if (!finite(v)) fail(std::string(key) + " is not a finite number");
  if (g.step_s < l.min_step_s)
    fail("walking.step_s " + num(g.step_s) + " s is below walking.min_step_s " +
         num(l.min_step_s));
  if (!(g.double_support_s > 0.0 && g.double_support_s < g.step_s))
    fail("walking.double_support_s " + num(g.double_support_s) +
         " s must lie in (0, walking.step_s " + num(g.step_s) + ")");
  if (g.start_hold_s < 0.0) fail("walking.start_hold_s " + num(g.start_hold_s) + " s is negative");
  if (g.end_hold_s < 0.0) fail("walking.end_hold_s " + num(g.end_hold_s) + " s is negative");
  if (g.swing_height_m < 0.0)
    fail("walking.swing_height_m " + num(g.swing_height_m) + " m is negative");
}

}  // namespace

const char* toString(Foot f) { return f == Foot::Left ? "left" : "right"; }

const std::array<BoxStepRow, 6>& boxStepTable() { return kBoxStep; }

FootstepPlan::FootstepPlan(const FootPose& left0, const FootPose& right0,
                           const std::vector<StepCommand>& steps, const GaitParams& gait,
                           const StepLimits& limits)
    : initial_{left0, right0}, gait_(gait) {
  // Timing and limits apply to every step; name the first one when there is one.
  validateGaitAndLimits(gait, limits, steps.empty() ? "walking" : stepName(0, steps[0].foot));

  if (!finite(left0)) throw InputError("initial left foot pose is not finite");
  if (!finite(right0)) throw InputError("initial right foot pose is not finite");
  {
    const double sep_l = lateralIn(right0, left0.p);   // left must be on the right foot's left
    const double sep_r = -lateralIn(left0, right0.p);  // right must be on the left foot's right
    const double sep = std::min(sep_l, sep_r);
    if (sep < limits.min_foot_separation_m)
      throw InputError("initial feet: lateral ankle spacing " + num(sep) +
                       " m is below walking.min_foot_separation_m " +
                       num(limits.min_foot_separation_m));
  }

  FootPose cur[2] = {left0, right0};
  steps_.reserve(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const int k = static_cast<int>(i);
    const StepCommand& c = steps[i];
    const std::string who = stepName(k, c.foot);
    if (c.foot != Foot::Left && c.foot != Foot::Right)
      throw InputError("step " + std::to_string(k + 1) + ": foot is neither left nor right");
    if (!finite(c.dx) || !finite(c.dy) || !finite(c.dyaw))
      throw InputError(who + ": displacement (dx " + num(c.dx) + ", dy " + num(c.dy) +
                       ", dyaw " + num(c.dyaw) + ") is not finite");
    const double len = std::hypot(c.dx, c.dy);
    if (len > limits.max_step_length_m)
      throw InputError(who + ": length " + num(len) + " m exceeds walking.max_step_length_m " +
                       num(limits.max_step_length_m));
    if (std::abs(c.dyaw) > limits.max_yaw_rad)
      throw InputError(who + ": yaw " + num(c.dyaw) + " rad exceeds walking.max_yaw_rad " +
                       num(limits.max_yaw_rad));

    PlannedStep s;
    s.index = k;
    s.foot = c.foot;
    s.from = cur[idx(c.foot)];
    s.to.p = s.from.p + Eigen::Vector2d(c.dx, c.dy);
    s.to.yaw = s.from.yaw + c.dyaw;
    const FootPose& stance = cur[idx(other(c.foot))];

    const double rel_yaw = angleDiff(s.to.yaw, stance.yaw);
    if (std::abs(rel_yaw) > limits.max_yaw_rad)
      throw InputError(who + ": yaw " + num(rel_yaw) +
                       " rad relative to the stance foot exceeds walking.max_yaw_rad " +
                       num(limits.max_yaw_rad));
    // Lateral ankle distance in the stance foot's frame, positive on the moving foot's own side.
    const double side = c.foot == Foot::Left ? 1.0 : -1.0;
    const double sep = side * lateralIn(stance, s.to.p);
    if (sep < limits.min_foot_separation_m)
      throw InputError(who + ": lands " + num(sep) + " m to the " + toString(c.foot) +
                       " of the stance foot (" + (sep < 0 ? "feet cross" : "too close") +
                       "), below walking.min_foot_separation_m " +
                       num(limits.min_foot_separation_m));

    if (!finite(c.pause_s) || c.pause_s < 0.0)
      throw InputError(who + ": pause " + num(c.pause_s) + " s must be >= 0");
    s.t_start = (steps_.empty() ? gait.start_hold_s : steps_.back().t_landing) + c.pause_s;
    s.t_liftoff = s.t_start + gait.double_support_s;
    s.t_landing = s.t_start + gait.step_s;
    s.box_step = 0;
    cur[idx(c.foot)] = s.to;
    steps_.push_back(s);
  }
  findZmpPoints();
}

FootstepPlan FootstepPlan::boxStep(int num_steps, double hip_spacing_m, const GaitParams& gait,
                                   const StepLimits& limits, const std::vector<double>& pauses_s) {
  if (num_steps < 0)
    throw InputError("box step: number of steps " + std::to_string(num_steps) + " is negative");
  if (!finite(hip_spacing_m) || hip_spacing_m <= 0.0)
    throw InputError("box step: hip spacing " + num(hip_spacing_m) + " m must be positive");
  if (!pauses_s.empty() && pauses_s.size() != static_cast<std::size_t>(num_steps))
    throw InputError("box step: " + std::to_string(pauses_s.size()) + " pauses for " +
                     std::to_string(num_steps) + " steps");
  const auto& table = boxStepTable();
  std::vector<StepCommand> cmds;
  cmds.reserve(static_cast<std::size_t>(num_steps));
  for (int k = 0; k < num_steps; ++k) {
    const BoxStepRow& r = table[static_cast<std::size_t>(k % 6)];
    StepCommand c;
    c.foot = r.foot;
    c.dx = r.dx;
    c.dy = r.dy;
    c.dyaw = 0.0;
    c.pause_s = pauses_s.empty() ? 0.0 : pauses_s[static_cast<std::size_t>(k)];
    cmds.push_back(c);
  }
  FootPose l, r;
  l.p = Eigen::Vector2d(0.0, +hip_spacing_m);
  r.p = Eigen::Vector2d(0.0, -hip_spacing_m);
  FootstepPlan plan(l, r, cmds, gait, limits);
  for (auto& s : plan.steps_) s.box_step = table[static_cast<std::size_t>(s.index % 6)].step;
  return plan;
}

std::size_t FootstepPlan::stopAfter(double t) {
  while (!steps_.empty() && steps_.back().t_start > t) steps_.pop_back();
  support_zmp_.resize(steps_.size());
  midpoint_zmp_.resize(steps_.size() + 1);
  return steps_.size();
}

double FootstepPlan::endTime() const {
  if (steps_.empty()) return gait_.start_hold_s;
  return steps_.back().t_landing + gait_.end_hold_s;
}

const PlannedStep* FootstepPlan::stepAt(double t) const {
  // Last step with t_start <= t.
  auto it = std::upper_bound(steps_.begin(), steps_.end(), t,
                             [](double v, const PlannedStep& s) { return v < s.t_start; });
  if (it == steps_.begin()) return nullptr;
  --it;
  return t < it->t_landing ? &*it : nullptr;
}

FootPose FootstepPlan::footAt(Foot f, double t) const {
  FootPose pose = initial_[idx(f)];
  for (const PlannedStep& s : steps_) {
    if (s.foot != f) continue;
    if (t < s.t_liftoff) return s.from;
    if (t < s.t_landing) {
      FootPose sw;
      sw.p = swingPosition(s, t).head<2>();
      sw.yaw = swingYaw(s, t);
      return sw;
    }
    pose = s.to;
  }
  return pose;
}

Eigen::Vector2d calcFootZmpPoint(const FootPose& p, Foot f, const GaitParams& g) {
  const double side = f == Foot::Left ? 1.0 : -1.0;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double fx = g.zmp_forward_m, fy = side * g.zmp_outward_m;
  return p.p + Eigen::Vector2d(c * fx - s * fy, s * fx + c * fy);
}

namespace {

/// Pose of foot f before step k starts (after every earlier step of that foot).
FootPose poseBefore(const std::vector<PlannedStep>& steps, const FootPose initial[2], Foot f,
                    int k) {
  for (int j = k - 1; j >= 0; --j)
    if (steps[static_cast<std::size_t>(j)].foot == f) return steps[static_cast<std::size_t>(j)].to;
  return initial[idx(f)];
}

}  // namespace

void FootstepPlan::findZmpPoints() {
  const GaitParams& g = gait_;
  const int n = static_cast<int>(steps_.size());
  midpoint_zmp_.clear();
  support_zmp_.clear();
  for (int k = 0; k <= n; ++k)
    midpoint_zmp_.push_back(0.5 * (calcFootZmpPoint(poseBefore(steps_, initial_, Foot::Left, k), Foot::Left, g) +
                                   calcFootZmpPoint(poseBefore(steps_, initial_, Foot::Right, k), Foot::Right, g)));
  for (int k = 0; k < n; ++k) {
    const Foot st = other(steps_[static_cast<std::size_t>(k)].foot);
    support_zmp_.push_back(calcFootZmpPoint(poseBefore(steps_, initial_, st, k), st, g));
  }
}

Eigen::Vector2d FootstepPlan::zmpReference(double t) const {
  const GaitParams& g = gait_;
  auto midpoint = [&](int k) -> const Eigen::Vector2d& {  // midpoint of the feet's ZMP points before step k
    return midpoint_zmp_[static_cast<std::size_t>(k)];
  };
  auto support = [&](int k) -> const Eigen::Vector2d& {  // where the ZMP sits in step k's single support
    return k < 0 ? midpoint_zmp_[0] : support_zmp_[static_cast<std::size_t>(k)];
  };

  if (steps_.empty() || t < steps_.front().t_start) return midpoint(0);
  const int n = static_cast<int>(steps_.size());
  const PlannedStep& last = steps_.back();
  if (t >= last.t_landing) {
    const double tau = clamp01((t - last.t_landing) / g.double_support_s);
    return blend(support(n - 1), midpoint(n), smoothstep(tau));
  }
  // Last step with t_start <= t (stepAt, but also covering a rounding gap between steps).
  auto it = std::upper_bound(steps_.begin(), steps_.end(), t,
                             [](double v, const PlannedStep& s) { return v < s.t_start; });
  const PlannedStep& s = *std::prev(it);
  const int k = s.index;
  if (t < s.t_liftoff) {
    const double tau = clamp01((t - s.t_start) / g.double_support_s);
    return blend(support(k - 1), support(k), smoothstep(tau));
  }
  return support(k);
}

Eigen::Vector3d FootstepPlan::swingPosition(const PlannedStep& s, double t) const {
  const double tau = clamp01((t - s.t_liftoff) / (s.t_landing - s.t_liftoff));
  const double a = minimumJerk(tau);
  const Eigen::Vector2d xy = blend(s.from.p, s.to.p, a);  // exactly `to` at tau = 1
  const double u = tau * (1.0 - tau);
  const double z = gait_.swing_height_m * 64.0 * u * u * u;
  return Eigen::Vector3d(xy.x(), xy.y(), z);
}

double FootstepPlan::swingYaw(const PlannedStep& s, double t) const {
  const double tau = clamp01((t - s.t_liftoff) / (s.t_landing - s.t_liftoff));
  const double a = minimumJerk(tau);
  return (1.0 - a) * s.from.yaw + a * s.to.yaw;
}

}  // namespace duet::robot
