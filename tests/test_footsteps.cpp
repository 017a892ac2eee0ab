// Footstep plans: the box-step table against docs/method.md §2, plan geometry and timing,
// the ZMP reference and the swing trajectory, and rejection of infeasible plans.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "duet/input_error.h"
#include "duet/robot/footsteps.h"

namespace {

using duet::InputError;
using duet::robot::boxStepTable;
using duet::robot::Foot;
using duet::robot::FootPose;
using duet::robot::FootstepPlan;
using duet::robot::GaitParams;
using duet::robot::PlannedStep;
using duet::robot::StepCommand;
using duet::robot::StepLimits;
using Eigen::Vector2d;

// ---- the table ----

struct ExpectedRow {
  int step;
  const char* count;
  Foot foot;
  double dx, dy;
  const char* kind;
  int dir_x, dir_y;
  const char* phrase;
};

// box_step.md, leader table, copied by hand; phrases from the follower table's last column.
const ExpectedRow kSpec[6] = {
    {1, "one", Foot::Left, +0.13, 0.0, "forward", +1, 0, "Step back"},
    {2, "two", Foot::Right, +0.13, -0.145, "diagonal fwd-right", +1, -1, "Step back and left"},
    {3, "three", Foot::Left, 0.0, -0.145, "side right (close)", 0, -1, "Step left"},
    {4, "four", Foot::Right, -0.13, 0.0, "backward", -1, 0, "Step forward"},
    {5, "five", Foot::Left, -0.13, +0.145, "diagonal back-left", -1, +1, "Step forward and right"},
    {6, "six", Foot::Right, 0.0, +0.145, "side left (close)", 0, +1, "Step right"},
};

int sgn(double v) { return (v > 0) - (v < 0); }

TEST(BoxStepTable, MatchesSpec) {
  const auto& t = boxStepTable();
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1));
    const auto& r = t[static_cast<std::size_t>(i)];
    const ExpectedRow& e = kSpec[i];
    EXPECT_EQ(r.step, e.step);
    EXPECT_STREQ(r.count_word, e.count);
    EXPECT_EQ(r.foot, e.foot);
    EXPECT_DOUBLE_EQ(r.dx, e.dx);
    EXPECT_DOUBLE_EQ(r.dy, e.dy);
    EXPECT_STREQ(r.kind, e.kind);
    EXPECT_EQ(r.dir_x, e.dir_x);
    EXPECT_EQ(r.dir_y, e.dir_y);
    EXPECT_STREQ(r.follower_phrase, e.phrase);
    // The cue points along the step.
    EXPECT_EQ(r.dir_x, sgn(r.dx));
    EXPECT_EQ(r.dir_y, sgn(r.dy));
    // Step lengths of the study: 0.13 m forward/backward, 0.145 m left/right.
    if (r.dx != 0) {
      EXPECT_DOUBLE_EQ(std::abs(r.dx), 0.13);
    }
    if (r.dy != 0) {
      EXPECT_DOUBLE_EQ(std::abs(r.dy), 0.145);
    }
    // Left and right feet alternate.
    EXPECT_EQ(r.foot, i % 2 == 0 ? Foot::Left : Foot::Right);
  }
}

TEST(BoxStepTable, PhraseIsTheFollowersMirroredStep) {
  // The follower faces -x: its forward is world -x, its left is world -y. It moves by the same
  // world displacement as the robot, so in its own frame the step is (-dx, -dy).
  for (const auto& r : boxStepTable()) {
    const int fwd = sgn(-r.dx), left = sgn(-r.dy);
    std::string p = "Step";
    if (fwd != 0) p += fwd > 0 ? " forward" : " back";
    if (fwd != 0 && left != 0) p += " and";
    if (left != 0) p += left > 0 ? " left" : " right";
    EXPECT_EQ(p, r.follower_phrase) << "step " << r.step;
  }
}

TEST(BoxStepTable, LoopCloses) {
  for (Foot f : {Foot::Left, Foot::Right}) {
    double sx = 0, sy = 0;
    for (const auto& r : boxStepTable())
      if (r.foot == f) sx += r.dx, sy += r.dy;
    EXPECT_NEAR(sx, 0.0, 1e-15);
    EXPECT_NEAR(sy, 0.0, 1e-15);
  }
}

// ---- plan geometry ----

void expectPose(const FootPose& a, const FootPose& b, double tol) {
  EXPECT_NEAR(a.p.x(), b.p.x(), tol);
  EXPECT_NEAR(a.p.y(), b.p.y(), tol);
  EXPECT_NEAR(a.yaw, b.yaw, tol);
}

TEST(BoxStepPlan, FeetReturnToStartAfter6And12Steps) {
  for (int n : {6, 12}) {
    SCOPED_TRACE(n);
    const FootstepPlan plan = FootstepPlan::boxStep(n);
    ASSERT_EQ(plan.steps().size(), static_cast<std::size_t>(n));
    FootPose l0, r0;
    l0.p = Vector2d(0, 0.075);
    r0.p = Vector2d(0, -0.075);
    expectPose(plan.footAt(Foot::Left, plan.endTime()), l0, 1e-12);
    expectPose(plan.footAt(Foot::Right, plan.endTime()), r0, 1e-12);
    expectPose(plan.footAt(Foot::Left, 0.0), l0, 0.0);
    expectPose(plan.footAt(Foot::Right, 0.0), r0, 0.0);
    for (const PlannedStep& s : plan.steps()) {
      EXPECT_EQ(s.box_step, s.index % 6 + 1);
      const auto& row = boxStepTable()[static_cast<std::size_t>(s.index % 6)];
      EXPECT_EQ(s.foot, row.foot);
      EXPECT_NEAR(s.to.p.x() - s.from.p.x(), row.dx, 1e-15);
      EXPECT_NEAR(s.to.p.y() - s.from.p.y(), row.dy, 1e-15);
    }
  }
}

TEST(BoxStepPlan, FeetNeverCrossAndClosingStepsKeepSpacing) {
  const FootstepPlan plan = FootstepPlan::boxStep(12);
  for (const PlannedStep& s : plan.steps()) {
    SCOPED_TRACE("step " + std::to_string(s.index + 1));
    const FootPose l = plan.footAt(Foot::Left, s.t_landing);
    const FootPose r = plan.footAt(Foot::Right, s.t_landing);
    EXPECT_GE(l.p.y() - r.p.y(), 0.15 - 1e-12);  // never closer than at the start
    if (s.box_step == 3 || s.box_step == 6) {
      EXPECT_NEAR(l.p.y() - r.p.y(), 0.15, 1e-12);
      EXPECT_NEAR(l.p.x() - r.p.x(), 0.0, 1e-12);
    }
  }
}

TEST(FootstepPlan, Timing) {
  GaitParams g;  // 1 step/s, 1.6 s holds
  g.double_support_s = 0.2;
  const FootstepPlan plan = FootstepPlan::boxStep(7, 0.075, g);
  for (const PlannedStep& s : plan.steps()) {
    const double k = s.index;
    EXPECT_NEAR(s.t_start, 1.6 + k, 1e-12);
    EXPECT_NEAR(s.t_liftoff, 1.8 + k, 1e-12);
    EXPECT_NEAR(s.t_landing, 2.6 + k, 1e-12);
    EXPECT_EQ(plan.stepAt(s.t_start + 1e-9), &s);
    EXPECT_EQ(plan.stepAt(s.t_landing - 1e-9), &s);
    // Before lift-off the foot is at `from`, after landing at `to`, exactly.
    expectPose(plan.footAt(s.foot, s.t_liftoff - 1e-9), s.from, 0.0);
    expectPose(plan.footAt(s.foot, s.t_landing), s.to, 0.0);
  }
  EXPECT_EQ(plan.stepAt(1.6 - 1e-9), nullptr);
  EXPECT_EQ(plan.stepAt(plan.steps().back().t_landing + 1e-9), nullptr);
  EXPECT_NEAR(plan.endTime(), 2.6 + 6 + 1.6, 1e-12);

  const FootstepPlan none = FootstepPlan::boxStep(0, 0.075, g);
  EXPECT_DOUBLE_EQ(none.endTime(), g.start_hold_s);
  EXPECT_EQ(none.stepAt(1.0), nullptr);
  // A slower gait stretches every step.
  g.step_s = 1.5;
  g.double_support_s = 0.3;
  const FootstepPlan slow = FootstepPlan::boxStep(3, 0.075, g);
  EXPECT_NEAR(slow.steps()[2].t_start, 1.6 + 3.0, 1e-12);
  EXPECT_NEAR(slow.steps()[2].t_liftoff, 1.6 + 3.3, 1e-12);
  EXPECT_NEAR(slow.steps()[2].t_landing, 1.6 + 4.5, 1e-12);
}

// ---- ZMP reference ----

Vector2d zmpPointOf(const FootPose& p, Foot f, const GaitParams& g) {
  const double side = f == Foot::Left ? 1.0 : -1.0;
  return p.p + Eigen::Rotation2Dd(p.yaw) * Vector2d(g.zmp_forward_m, side * g.zmp_outward_m);
}

Foot otherFoot(Foot f) { return f == Foot::Left ? Foot::Right : Foot::Left; }

TEST(ZmpReference, HoldsAtMidpointAndEndsAtMidpoint) {
  const GaitParams g;
  const FootstepPlan plan = FootstepPlan::boxStep(6);
  const Vector2d mid(0.025, 0.0);  // both feet's ZMP points: (0.025, +-0.085)
  EXPECT_NEAR((plan.zmpReference(0.0) - mid).norm(), 0.0, 1e-15);
  EXPECT_NEAR((plan.zmpReference(1.6 - 1e-9) - mid).norm(), 0.0, 1e-15);
  const double t_end = plan.steps().back().t_landing;
  EXPECT_NEAR((plan.zmpReference(t_end + g.double_support_s) - mid).norm(), 0.0, 1e-15);
  EXPECT_NEAR((plan.zmpReference(plan.endTime()) - mid).norm(), 0.0, 1e-15);
  EXPECT_NEAR((plan.zmpReference(plan.endTime() + 10) - mid).norm(), 0.0, 1e-15);
}

TEST(ZmpReference, Continuous) {
  // Every 1 ms over the whole plan (two loops, with a yawed variant below). Between two samples
  // the smoothstep s(tau) = 3 tau^2 - 2 tau^3 moves the ZMP by at most max|s'| * D * dt / T_ds
  // = 1.5 * D * dt / T_ds, D = the distance between consecutive support points. In the box step
  // D reaches 0.315 m (left stance ZMP (0.155, 0.085) to right stance (0.155, -0.23)), so the
  // legitimate per-sample motion is up to 1.5 * 0.315 * 0.001 / 0.2 = 2.4 mm (a 2.4 m/s peak);
  // a fixed 1 mm bound would fail on a correct reference. A discontinuity would show as a jump
  // of order D (>= 0.085 m here), far above the bound. Breakpoints are also checked directly.
  const GaitParams g;
  const FootstepPlan plan = FootstepPlan::boxStep(12);
  double d_max = 0;
  for (const PlannedStep& s : plan.steps())
    d_max = std::max(d_max, (plan.zmpReference(s.t_liftoff) - plan.zmpReference(s.t_start)).norm());
  const double t_last = plan.steps().back().t_landing;
  d_max = std::max(
      d_max, (plan.zmpReference(t_last + g.double_support_s) - plan.zmpReference(t_last)).norm());
  EXPECT_NEAR(d_max, std::hypot(0.0, 0.085 + 0.23), 1e-12);

  const double dt = 1e-3;
  const double bound = 1.5 * d_max * dt / g.double_support_s + 1e-12;
  double max_jump = 0;
  Vector2d prev = plan.zmpReference(0.0);
  const int n = static_cast<int>(std::ceil((plan.endTime() + 0.5) / dt));
  for (int i = 1; i <= n; ++i) {
    const Vector2d z = plan.zmpReference(i * dt);
    ASSERT_TRUE(z.allFinite());
    max_jump = std::max(max_jump, (z - prev).norm());
    prev = z;
  }
  EXPECT_LE(max_jump, bound);
  EXPECT_GT(max_jump, 0.95 * bound);  // the bound is tight: the smoothstep's peak slope shows

  // At every breakpoint, left and right limits agree.
  const double eps = 1e-9;
  for (const PlannedStep& s : plan.steps())
    for (double tb : {s.t_start, s.t_liftoff, s.t_landing})
      EXPECT_LT((plan.zmpReference(tb + eps) - plan.zmpReference(tb - eps)).norm(), 1e-7);
  EXPECT_LT((plan.zmpReference(t_last + g.double_support_s + eps) -
             plan.zmpReference(t_last + g.double_support_s - eps))
                .norm(),
            1e-7);
}

TEST(ZmpReference, ContinuousWithYawAndRepeatedFoot) {
  // A general plan: yawed feet, the same foot stepping twice in a row.
  FootPose l0, r0;
  l0.p = Vector2d(0.0, 0.1);
  r0.p = Vector2d(0.0, -0.1);
  const std::vector<StepCommand> cmds = {
      {Foot::Left, 0.1, 0.02, 0.2}, {Foot::Right, 0.2, 0.0, 0.2}, {Foot::Right, 0.05, 0.0, 0.1},
      {Foot::Left, 0.15, -0.02, 0.1}};
  const FootstepPlan plan(l0, r0, cmds);
  const double dt = 1e-3;
  Vector2d prev = plan.zmpReference(0.0);
  double max_jump = 0;
  for (int i = 1; i * dt <= plan.endTime() + 0.5; ++i) {
    const Vector2d z = plan.zmpReference(i * dt);
    max_jump = std::max(max_jump, (z - prev).norm());
    prev = z;
  }
  EXPECT_LT(max_jump, 1.5 * 0.3 * dt / 0.2);  // support points here are < 0.3 m apart
}

TEST(ZmpReference, AtTheStanceFootsZmpPointDuringSingleSupport) {
  const GaitParams g;
  const FootstepPlan plan = FootstepPlan::boxStep(12);
  const double half_len = 0.210 / 2, half_wid = 0.14 / 2;
  for (const PlannedStep& s : plan.steps()) {
    SCOPED_TRACE("step " + std::to_string(s.index + 1));
    const Foot st = otherFoot(s.foot);
    for (double t = s.t_liftoff; t < s.t_landing; t += 0.01) {
      const FootPose p = plan.footAt(st, t);
      const Vector2d z = plan.zmpReference(t);
      // In the stance foot's frame, relative to the contact box centre (= the ZMP point).
      const Vector2d c = zmpPointOf(p, st, g);
      const Vector2d local = Eigen::Rotation2Dd(-p.yaw) * (z - c);
      EXPECT_LE(std::abs(local.x()), half_len);
      EXPECT_LE(std::abs(local.y()), half_wid);
      EXPECT_NEAR(local.norm(), 0.0, 1e-12);  // at the centre itself
    }
  }
}

// ---- swing ----

TEST(Swing, HeightEndsPeakAndLanding) {
  const GaitParams g;
  const FootstepPlan plan = FootstepPlan::boxStep(6);
  for (const PlannedStep& s : plan.steps()) {
    SCOPED_TRACE("step " + std::to_string(s.index + 1));
    EXPECT_EQ(plan.swingPosition(s, s.t_liftoff).z(), 0.0);
    EXPECT_EQ(plan.swingPosition(s, s.t_landing).z(), 0.0);
    const double t_mid = 0.5 * (s.t_liftoff + s.t_landing);
    EXPECT_NEAR(plan.swingPosition(s, t_mid).z(), g.swing_height_m, 1e-12);
    double z_max = 0;
    for (double t = s.t_liftoff; t <= s.t_landing; t += 1e-3)
      z_max = std::max(z_max, plan.swingPosition(s, t).z());
    EXPECT_LE(z_max, g.swing_height_m + 1e-15);
    // Lands exactly at `to`, starts exactly at `from`, and clamps outside the swing.
    const Eigen::Vector3d land = plan.swingPosition(s, s.t_landing);
    EXPECT_EQ(land.x(), s.to.p.x());
    EXPECT_EQ(land.y(), s.to.p.y());
    EXPECT_EQ(plan.swingPosition(s, s.t_landing + 0.5), land);
    const Eigen::Vector3d lift = plan.swingPosition(s, s.t_liftoff - 0.5);
    EXPECT_EQ(lift.x(), s.from.p.x());
    EXPECT_EQ(lift.y(), s.from.p.y());
    EXPECT_EQ(lift.z(), 0.0);
    // footAt follows the swing in between.
    const FootPose mid = plan.footAt(s.foot, t_mid);
    EXPECT_EQ(mid.p, plan.swingPosition(s, t_mid).head<2>());
  }
}

TEST(Swing, ZeroVelocityAndAccelerationAtEnds) {
  // A yawed diagonal step so that x, y, z and yaw all move.
  FootPose l0, r0;
  l0.p = Vector2d(0.0, 0.075);
  r0.p = Vector2d(0.0, -0.075);
  const FootstepPlan plan(l0, r0, {{Foot::Left, 0.13, 0.1, 0.3}});
  const PlannedStep& s = plan.steps()[0];
  const double T = s.t_landing - s.t_liftoff;  // 0.8 s
  auto q = [&](double t) {
    const Eigen::Vector3d p = plan.swingPosition(s, t);
    return Eigen::Vector4d(p.x(), p.y(), p.z(), plan.swingYaw(s, t));
  };
  // One-sided differences into the swing (outside it the trajectory is clamped). Near an end
  // every coordinate is c * u^3 (u = time from the end), c <= 10 * 0.3 rad / T^3 ~ 6 / s^3
  // (jerk at the ends is non-zero), so the first difference is ~c h^2 and the second ~6 c h:
  // h = 1e-5 s gives velocity ~1e-9, and h = 1e-8 s gives acceleration ~4e-7, both below 1e-6.
  // x and yaw start at 0, so near lift-off their tiny motion is resolved; coordinates that are
  // non-zero at an end do not move by a representable amount within ha (exactly 0 then).
  const double hv = 1e-5, ha = 1e-8;
  for (int end = 0; end < 2; ++end) {
    const double t0 = end == 0 ? s.t_liftoff : s.t_landing;
    const double d = end == 0 ? 1.0 : -1.0;  // step inward
    const Eigen::Vector4d v = (q(t0 + d * hv) - q(t0)) / hv;
    const Eigen::Vector4d a = (q(t0 + 2 * d * ha) - 2 * q(t0 + d * ha) + q(t0)) / (ha * ha);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(std::abs(v[i]), 1e-6) << "end " << end << " coordinate " << i;
      EXPECT_LT(std::abs(a[i]), 1e-6) << "end " << end << " coordinate " << i;
    }
  }
  // Not vacuous: mid-swing, the same differences are large.
  const double tm = s.t_liftoff + 0.25 * T;
  const Eigen::Vector4d vm = (q(tm + hv) - q(tm)) / hv;
  EXPECT_GT(std::abs(vm[0]), 0.05);
  EXPECT_GT(std::abs(vm[2]), 0.05);
  EXPECT_GT(std::abs(vm[3]), 0.1);
  // Lands exactly at `to`, yaw included.
  EXPECT_EQ(plan.swingYaw(s, s.t_landing), s.to.yaw);
  EXPECT_EQ(plan.footAt(Foot::Left, s.t_landing).yaw, s.to.yaw);
}

// ---- infeasible input ----

std::string messageOf(const FootPose& l0, const FootPose& r0, const std::vector<StepCommand>& c,
                      const GaitParams& g = {}, const StepLimits& lim = {}) {
  try {
    FootstepPlan plan(l0, r0, c, g, lim);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class Infeasible : public ::testing::Test {
 protected:
  void SetUp() override {
    l0.p = Vector2d(0, 0.075);
    r0.p = Vector2d(0, -0.075);
  }
  static void expectOneLine(const std::string& msg, const std::string& step,
                            const std::string& key) {
    SCOPED_TRACE(msg);
    ASSERT_FALSE(msg.empty()) << "no InputError";
    EXPECT_EQ(msg.find('\n'), std::string::npos);
    EXPECT_EQ(msg.rfind(step, 0), 0u) << "should start with " << step;
    EXPECT_NE(msg.find(key), std::string::npos) << "should name " << key;
  }
  FootPose l0, r0;
};

TEST_F(Infeasible, TooLongStep) {
  const std::string m = messageOf(l0, r0, {{Foot::Left, 0.1, 0, 0}, {Foot::Right, 0.5, 0, 0}});
  expectOneLine(m, "step 2 (right foot)", "walking.max_step_length_m");
  EXPECT_NE(m.find("0.500"), std::string::npos);
}

TEST_F(Infeasible, FeetCrossing) {
  // Left foot moved to y = -0.2 while the right is at -0.075. From y = 0.05 that is a 0.25 m
  // step (the length limit itself), so only the crossing is wrong.
  FootPose l = l0;
  l.p.y() = 0.05;
  const std::string m = messageOf(l, r0, {{Foot::Left, 0, -0.25, 0}});
  expectOneLine(m, "step 1 (left foot)", "walking.min_foot_separation_m");
  EXPECT_NE(m.find("cross"), std::string::npos);
  // From the standard start (a 0.275 m step) with the length limit relaxed: the same.
  StepLimits lim;
  lim.max_step_length_m = 0.5;
  expectOneLine(messageOf(l0, r0, {{Foot::Left, 0, -0.275, 0}}, {}, lim), "step 1 (left foot)",
                "walking.min_foot_separation_m");
  // Too close without crossing: the right foot moved to 0.05 m right of the left.
  expectOneLine(messageOf(l0, r0, {{Foot::Right, 0.0, 0.1, 0}}), "step 1 (right foot)",
                "walking.min_foot_separation_m");
}

TEST_F(Infeasible, TooShortStepDuration) {
  GaitParams g;
  g.step_s = 0.2;
  g.double_support_s = 0.05;
  expectOneLine(messageOf(l0, r0, {{Foot::Left, 0.1, 0, 0}}, g), "step 1 (left foot)",
                "walking.min_step_s");
  g.step_s = 1.0;
  g.double_support_s = 1.0;
  expectOneLine(messageOf(l0, r0, {{Foot::Left, 0.1, 0, 0}}, g), "step 1 (left foot)",
                "walking.double_support_s");
  g.double_support_s = 0.0;
  expectOneLine(messageOf(l0, r0, {{Foot::Left, 0.1, 0, 0}}, g), "step 1 (left foot)",
                "walking.double_support_s");
  // The box step with the same gait.
  g.step_s = 0.2;
  g.double_support_s = 0.05;
  EXPECT_THROW(FootstepPlan::boxStep(6, 0.075, g), InputError);
}

TEST_F(Infeasible, NonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string m =
      messageOf(l0, r0, {{Foot::Left, 0.1, 0, 0}, {Foot::Right, 0.1, 0, 0}, {Foot::Left, nan, 0, 0}});
  expectOneLine(m, "step 3 (left foot)", "not finite");
  FootPose bad = l0;
  bad.p.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(FootstepPlan(bad, r0, {}), InputError);
  GaitParams g;
  g.swing_height_m = nan;
  expectOneLine(messageOf(l0, r0, {{Foot::Right, 0.1, 0, 0}}, g), "step 1 (right foot)",
                "walking.swing_height_m");
}

TEST_F(Infeasible, TooMuchYaw) {
  expectOneLine(messageOf(l0, r0, {{Foot::Left, 0.1, 0, 1.0}}), "step 1 (left foot)",
                "walking.max_yaw_rad");
  // A turn in 0.3 rad steps is fine: each foot turns 0.3, the feet never differ by more.
  EXPECT_NO_THROW(FootstepPlan(l0, r0,
                               {{Foot::Left, 0.05, 0, 0.3},
                                {Foot::Right, 0.05, 0, 0.3},
                                {Foot::Left, 0.05, 0.0, 0.3}}));
}

TEST_F(Infeasible, BoxStepWithFeetTooClose) {
  // Hip spacing 0.04: feet 0.08 m apart, below the 0.10 m minimum.
  try {
    FootstepPlan::boxStep(6, 0.04);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("walking.min_foot_separation_m"), std::string::npos);
  }
  EXPECT_THROW(FootstepPlan::boxStep(-1), InputError);
}

}  // namespace

TEST(FootstepPlan, PausesDelayTheFollowingSteps) {
  GaitParams g;
  const FootstepPlan plan = FootstepPlan::boxStep(3, 0.075, g, StepLimits{}, {0.0, 0.7, 0.25});
  const auto& s = plan.steps();
  EXPECT_NEAR(s[0].t_start, g.start_hold_s, 1e-12);
  EXPECT_NEAR(s[1].t_start, s[0].t_landing + 0.7, 1e-12);
  EXPECT_NEAR(s[2].t_start, s[1].t_landing + 0.25, 1e-12);
  // During a pause both feet stand and the ZMP stays on the previous stance foot.
  const double mid_pause = s[0].t_landing + 0.35;
  EXPECT_EQ(plan.stepAt(mid_pause), nullptr);
  EXPECT_LT((plan.zmpReference(mid_pause) - plan.zmpReference(s[0].t_landing - 1e-6)).norm(), 1e-9);
  EXPECT_THROW(FootstepPlan::boxStep(3, 0.075, g, StepLimits{}, {0.0, -0.1, 0.0}), duet::InputError);
  EXPECT_THROW(FootstepPlan::boxStep(3, 0.075, g, StepLimits{}, {0.0}), duet::InputError);
}

TEST(FootstepPlan, StopAfterKeepsTheStepInProgress) {
  FootstepPlan plan = FootstepPlan::boxStep(6);
  const double t = plan.steps()[2].t_start + 0.4;  // during step 3
  EXPECT_EQ(plan.stopAfter(t), 3u);
  EXPECT_NEAR(plan.endTime(), plan.steps()[2].t_landing + plan.gait().end_hold_s, 1e-12);
  EXPECT_EQ(plan.stepAt(plan.steps()[2].t_landing + 0.5), nullptr);
}
