// The legibility channels (metrics.h CueChannel): per robot step, over [its cue onset, its
// lift-off], what changed on each channel, whatever the trial's signal set was. Thresholds are
// the follower model's population medians (human/perception.h, sources in docs/parameters.md).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "duet/human/perception.h"
#include "metrics_internal.h"

namespace duet::experiments::detail {

namespace {

/// One channel's sums over the steps.
struct ChannelSum {
  double magnitude = 0, agreement = 0, lead = 0;
  int steps = 0, detected = 0, agreed = 0;
  void finish(CueChannel& c) const {
    c.present = steps > 0;
    c.detected_steps = detected;
    if (steps) c.magnitude = magnitude / steps;
    if (agreed) c.agreement = agreement / agreed;
    if (detected) c.lead_s = lead / detected;
  }
};

/// The largest change of a channel in one step's window and when it first passed the threshold.
struct Excursion {
  double size = 0;
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();  ///< the change at its largest (base frame)
  double crossed = kNaN;                          ///< first time size >= threshold, s
  void see(double t, double s, const Eigen::Vector2d& d, double threshold) {
    if (s > size) size = s, dir = d;
    if (std::isnan(crossed) && s >= threshold) crossed = t;
  }
};

// A change below 0.1 mm (0.1 mrad, a hundredth of any threshold) has no direction to speak of.
double agreementOf(const Eigen::Vector2d& change, const Eigen::Vector2d& step) {
  return change.norm() > 1e-4 ? std::max(0.0, change.normalized().dot(step)) : 0.0;
}

void add(ChannelSum& sum, const Excursion& x, const RobotStep& s) {
  sum.magnitude += x.size;
  ++sum.steps;
  if (std::isnan(x.crossed)) return;
  ++sum.detected;
  sum.lead += s.liftoff - x.crossed;
  sum.agreement += agreementOf(x.dir, s.dir);
  ++sum.agreed;
}

/// The robot's start-hold wrist force per hand (mean |f| over the hold): the Weber reference.
std::array<double, 2> calcHoldForce(const MetricsInput& in) {
  std::array<double, 2> f{0, 0};
  for (std::size_t h = 0; h < 2; ++h) {
    long n = 0;
    for (std::size_t i = 0; i < in.t.size(); ++i)
      if (in.t[i] >= in.hold_start && in.t[i] < in.hold_end) f[h] += in.f_norm[h][i], ++n;
    if (n) f[h] /= double(n);
  }
  return f;
}

/// COM over the feet midpoint, in the base's heading frame (x-y), m.
Eigen::Vector2d calcSway(const MetricsInput& in, std::size_t i) {
  const std::size_t k = indexAt(in.frames.t, in.t[i]);
  const auto& soles = in.frames.sole_W[k];
  const SimTK::Vec3 mid = 0.5 * (soles[0] + soles[1]);
  const SimTK::Vec2& com = in.r.samples[i].robot.com;
  const SimTK::Vec3 d_B = ~in.frames.R_WB[k] * SimTK::Vec3(com[0] - mid[0], com[1] - mid[1], 0);
  return {d_B[0], d_B[1]};
}

int countWords(const std::string& text) {
  std::istringstream s(text);
  int n = 0;
  for (std::string w; s >> w;) ++n;
  return n;
}

}  // namespace

void addChannels(const MetricsInput& in, TrialMetrics& m) {
  const human::PerceptionParams median;
  const std::array<double, 2> hold_force = calcHoldForce(in);
  ChannelSum disp, force, torso, sway, audio;
  double lead_sum = 0;
  int lead_n = 0;
  for (const RobotStep& s : in.robot_steps) {
    if (in.t.empty()) break;
    const std::size_t h = std::size_t(s.foot), a = indexAt(in.t, s.onset), b = indexAt(in.t, s.liftoff);
    const RobotSample& s0 = in.r.samples[a].robot;
    const Eigen::Vector2d sway0 = calcSway(in, a);
    Excursion xd, xf, xt, xs;
    for (std::size_t i = a; i <= b; ++i) {
      const RobotSample& si = in.r.samples[i].robot;
      const double t = in.t[i];
      const Eigen::Vector2d d(si.hand_B[h][0] - s0.hand_B[h][0], si.hand_B[h][1] - s0.hand_B[h][1]);
      xd.see(t, d.norm(), d, median.displacement.threshold);
      if (hold_force[h] > 0) {
        const SimTK::Vec3 df = si.wrist_force_B[h] - s0.wrist_force_B[h];
        // The F/T reads the follower's force on the robot: the robot's on the follower is -df.
        xf.see(t, df.norm() / hold_force[h], Eigen::Vector2d(-df[0], -df[1]), median.force_weber_fraction);
      }
      // The stepping side's shoulder moves forward by -side * yaw (left: side = +1).
      const double dyaw = si.torso_yaw - s0.torso_yaw, side = s.foot == 0 ? 1.0 : -1.0;
      xt.see(t, std::abs(dyaw), Eigen::Vector2d(-side * dyaw, 0), median.torso.threshold);
      const Eigen::Vector2d ds = calcSway(in, i) - sway0;
      xs.see(t, ds.norm(), ds, median.sway.threshold);
    }
    add(disp, xd, s);
    if (hold_force[h] > 0) add(force, xf, s);
    add(torso, xt, s);
    add(sway, xs, s);
    double speech = kNaN;
    int words = 0;
    for (const auto& e : in.r.events)
      if (e.actor == Actor::Robot && e.kind == EventKind::Speech && e.t >= s.onset - 1e-9 && e.t <= s.liftoff) {
        speech = e.t, words = countWords(e.text);
        break;
      }
    audio.magnitude += words;
    ++audio.steps;
    if (!std::isnan(speech)) ++audio.detected, audio.lead += s.liftoff - speech;
    double first = speech;
    for (const Excursion* x : {&xd, &xf, &xt, &xs})
      if (!std::isnan(x->crossed) && !(x->crossed >= first)) first = x->crossed;
    if (!std::isnan(first)) lead_sum += s.liftoff - first, ++lead_n;
  }
  disp.finish(m.haptic_displacement);
  force.finish(m.haptic_force);
  torso.finish(m.visual_torso);
  sway.finish(m.visual_sway);
  audio.finish(m.audio);  // speech has no direction: its agreement stays absent
  if (lead_n) m.cue_lead_time_s = lead_sum / lead_n;
  double sum = 0;
  int n = 0;
  for (const CueChannel* c : {&m.haptic_displacement, &m.haptic_force, &m.visual_torso, &m.visual_sway})
    if (c->agreement) sum += *c->agreement, ++n;
  if (n) m.cue_direction_agreement = sum / n;
}

}  // namespace duet::experiments::detail
