// computeMetrics: the trial's robot steps and hold, hand interaction, smoothness, the follower's
// figures, and the JSON. The channels, comfort and confidence are in metrics_*.cpp.
#include "duet/experiments/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "duet/robot/footsteps.h"
#include "duet/robot/robot.h"
#include "metrics_internal.h"

namespace duet::experiments {

namespace {

constexpr double kIsoHandQuasiStaticN = 140;  // ISO/TS 15066 Annex A, hand/finger
constexpr double kIsoHandTransientN = 280;
constexpr double kIsoTransientWindowS = 0.5;  // transient contact lasts <= 0.5 s

double square(double x) { return x * x; }

}  // namespace

// ---- frames -------------------------------------------------------------------------------------

void recordFrames(TrialParams& p, RobotFrames& out) {
  if (p.on_sample) throw std::logic_error("recordFrames: TrialParams::on_sample is already set");
  p.on_sample = [&out](const coupling::CoSimulation& sim) {
    const SimTK::State& s = sim.getState();  // realized to Dynamics in the tick
    const auto& robot = sim.robot();
    std::array<SimTK::Vec3, 2> hands, soles;
    for (int side = 0; side < 2; ++side) {
      hands[std::size_t(side)] = robot.findLinkTransformInGround(s, robot::ReemcNames::hand[side]).p();
      soles[std::size_t(side)] = robot.findLinkTransformInGround(s, robot::ReemcNames::sole[side]).p();
    }
    out.t.push_back(s.getTime());
    out.hand_W.push_back(hands);
    out.sole_W.push_back(soles);
    out.R_WB.push_back(robot.findLinkTransformInGround(s, robot::ReemcNames::base).R());
  };
}

// ---- the trial's steps and hold -------------------------------------------------------------

namespace detail {

std::size_t indexAt(const std::vector<double>& t, double time) {
  const auto it = std::lower_bound(t.begin(), t.end(), time - 1e-9);
  return std::min<std::size_t>(std::size_t(it - t.begin()), t.empty() ? 0 : t.size() - 1);
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / double(v.size()));
}

namespace {

/// The first landing of `foot` by `actor` after t, or NaN.
double findLanding(const std::vector<TrialEvent>& events, Actor actor, int foot, double t) {
  for (const auto& e : events)
    if (e.actor == actor && e.kind == EventKind::Landing && e.t > t && e.foot == foot) return e.t;
  return kNaN;
}

/// The stepping foot's sole travel between lift-off and landing, from the frames (m).
double measureStepLength(const RobotFrames& f, const RobotStep& s) {
  if (f.t.empty() || std::isnan(s.landing)) return kNaN;
  const std::size_t a = indexAt(f.t, s.liftoff), b = indexAt(f.t, s.landing);
  const SimTK::Vec3 d = f.sole_W[b][std::size_t(s.foot)] - f.sole_W[a][std::size_t(s.foot)];
  return std::hypot(d[0], d[1]);
}

/// The robot's steps that lifted off (events), with their plan and cue onset from the schedule
/// or, without one, the previous landing as the cycle's start.
std::vector<RobotStep> findRobotSteps(const TrialResult& r, const RobotFrames& frames, double hold_start) {
  std::vector<RobotStep> steps;
  for (const auto& e : r.events) {
    if (e.actor != Actor::Robot || e.kind != EventKind::Liftoff || e.step <= 0) continue;
    if (std::any_of(steps.begin(), steps.end(), [&](const RobotStep& s) { return s.step == e.step; })) continue;
    RobotStep s;
    s.step = e.step;
    s.foot = e.foot == 1 ? 1 : 0;
    s.liftoff = e.t;
    s.landing = findLanding(r.events, Actor::Robot, s.foot, e.t);
    s.box_step = (e.step - 1) % 6 + 1;
    s.onset = steps.empty() ? hold_start : steps.back().landing;
    if (std::isnan(s.onset)) s.onset = steps.back().liftoff;
    s.begun = s.onset;
    if (r.schedule && std::size_t(e.step) <= r.schedule->plan.steps().size()) {
      const robot::PlannedStep& ps = r.schedule->plan.steps()[std::size_t(e.step - 1)];
      if (ps.box_step > 0) s.box_step = ps.box_step;
      s.length_m = (ps.to.p - ps.from.p).norm();
      s.onset = ps.t_start;
      for (const auto& c : r.schedule->cues)
        if (c.step_index == ps.index) s.onset = c.cue_onset_s;
      s.begun = std::min(ps.t_start, s.onset);
    } else {
      s.length_m = measureStepLength(frames, s);
    }
    s.onset = std::min(s.onset, s.liftoff);
    const auto& row = robot::boxStepTable()[std::size_t(s.box_step - 1)];
    s.dir = Eigen::Vector2d(row.dir_x, row.dir_y).normalized();
    steps.push_back(s);
  }
  std::sort(steps.begin(), steps.end(), [](const RobotStep& a, const RobotStep& b) { return a.step < b.step; });
  // Without a schedule the first cycle has no previous landing: it starts as long before its
  // lift-off as the second one does after the first landing.
  if (!r.schedule && steps.size() >= 2 && std::isfinite(steps[0].landing)) {
    const double gap = steps[1].liftoff - steps[0].landing;
    steps[0].onset = steps[0].begun = std::clamp(steps[0].liftoff - gap, hold_start, steps[0].liftoff);
  }
  return steps;
}

}  // namespace

MetricsInput makeMetricsInput(const TrialResult& r, const TrialParams& p, const RobotFrames& frames) {
  MetricsInput in{r, frames, p.sample_rate_hz, {}, {}, {}, 1.0, 0, 0};
  in.t = column(r.samples, [](const Sample& s) { return s.robot.t; });
  for (std::size_t h = 0; h < 2; ++h)
    in.f_norm[h] = column(r.samples, [h](const Sample& s) {
      const SimTK::Vec3& f = s.robot.wrist_force_B[h];
      return std::sqrt(square(f[0]) + square(f[1]) + square(f[2]));
    });
  // The partners settle into the hold first: the follower attends from attend_after_s.
  in.hold_start = p.partner.follower.perception.attend_after_s;
  in.follower_mass_kg = p.partner.body.mass_kg;
  in.robot_steps = findRobotSteps(r, frames, in.hold_start);
  const double t_last = in.t.empty() ? r.duration_s : in.t.back();
  in.hold_end = in.robot_steps.empty() ? t_last : in.robot_steps.front().onset;
  in.stepping_end = t_last;
  if (!in.robot_steps.empty()) {
    double last = in.robot_steps.back().landing;
    if (std::isnan(last)) last = t_last;
    in.stepping_end = std::min(t_last, last);
  }
  return in;
}

}  // namespace detail

// ---- hand interaction, smoothness, the follower's figures -----------------------------------

namespace {

using detail::indexAt;
using detail::MetricsInput;
using detail::RobotStep;

double maxOf(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

/// A window [from, to] of the stepping time (s).
struct Window {
  double from = 0, to = 0;
};

using Path = std::vector<std::array<double, 3>>;

/// A path low-passed (kSmoothingCutoffHz, zero lag) and its jerk, per axis.
struct SmoothedPath {
  Path p;
  std::array<std::vector<double>, 3> jerk;
};

SmoothedPath smoothPath(const Path& path, double rate) {
  SmoothedPath s;
  s.p.resize(path.size());
  for (std::size_t c = 0; c < 3; ++c) {
    std::vector<double> x(path.size());
    for (std::size_t i = 0; i < path.size(); ++i) x[i] = path[i][c];
    x = lowPassZeroPhase(x, rate, detail::kSmoothingCutoffHz);
    for (std::size_t i = 0; i < path.size(); ++i) s.p[i][c] = x[i];
    s.jerk[c] = derivative(x, 1 / rate, 3);
  }
  return s;
}

/// Jerk RMS over [t0, t1] and the mean LDLJ over the windows of 3-D paths (one per hand).
void calcSmoothness(const std::vector<double>& t, const std::array<Path, 2>& paths, double rate,
                    const std::vector<Window>& windows, double& jerk_rms, std::optional<double>& ldlj) {
  const double dt = 1 / rate;
  double sum_sq = 0, ldlj_sum = 0;
  long count = 0;
  int ldlj_n = 0;
  const double t0 = windows.empty() ? 0 : windows.front().from, t1 = windows.empty() ? 0 : windows.back().to;
  for (const auto& path : paths) {
    const SmoothedPath sp = smoothPath(path, rate);
    const Path& smooth = sp.p;
    const auto& jerk = sp.jerk;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t0 && t[i] <= t1) sum_sq += square(jerk[0][i]) + square(jerk[1][i]) + square(jerk[2][i]), ++count;
    for (const auto& w : windows) {
      const std::size_t a = indexAt(t, w.from), b = indexAt(t, w.to);
      if (b <= a) continue;
      const auto v = logDimensionlessJerk({smooth.begin() + long(a), smooth.begin() + long(b) + 1}, dt);
      if (v) ldlj_sum += *v, ++ldlj_n;
    }
  }
  jerk_rms = count ? std::sqrt(sum_sq / double(count)) : 0;
  if (ldlj_n) ldlj = ldlj_sum / ldlj_n;
}

/// Mean over hands and windows of the hand's squared-jerk integral over that of a minimum-jerk
/// movement of the follower's own COM across the window (calcMinimumJerkSquaredJerk: A its
/// horizontal travel, T the window; Flash & Hogan 1985): the jerk imposed on the hands in units
/// of the follower's own smooth movement, so slower hands do not read jerkier (docs/metrics.md).
/// Windows where the COM travels under 1 cm are skipped (no own movement to compare with).
std::optional<double> calcHandJerkRatio(const std::vector<double>& t, const std::array<Path, 2>& hands,
                                        const std::vector<SimTK::Vec2>& com, double rate,
                                        const std::vector<Window>& windows) {
  const double dt = 1 / rate;
  double sum = 0;
  int n = 0;
  for (const auto& hand : hands) {
    const SmoothedPath sp = smoothPath(hand, rate);
    for (const auto& w : windows) {
      const std::size_t a = indexAt(t, w.from), b = indexAt(t, w.to);
      const double T = dt * double(b - a), A = (com[b] - com[a]).norm();
      if (b <= a + 8 || A < 0.01) continue;
      double integral = 0;  // trapezoid rule
      for (std::size_t i = a; i <= b; ++i)
        integral += (i == a || i == b ? 0.5 : 1.0) * dt *
                    (square(sp.jerk[0][i]) + square(sp.jerk[1][i]) + square(sp.jerk[2][i]));
      sum += integral / calcMinimumJerkSquaredJerk(A, T, rate, detail::kSmoothingCutoffHz), ++n;
    }
  }
  if (!n) return std::nullopt;
  return sum / n;
}

std::vector<Window> landedSteps(const std::vector<RobotStep>& steps) {
  std::vector<Window> w;
  for (const auto& s : steps)
    if (!std::isnan(s.landing)) w.push_back({s.liftoff, s.landing});
  return w;
}

/// Hand interaction: what the partner exerts at each wrist F/T, base frame.
void addHandInteraction(const MetricsInput& in, TrialMetrics& m) {
  const double dt = 1 / in.rate;
  for (std::size_t h = 0; h < 2; ++h) {
    std::vector<double> horizontal, vertical;
    for (const Sample& s : in.r.samples) {
      const SimTK::Vec3& f = s.robot.wrist_force_B[h];
      horizontal.push_back(std::hypot(f[0], f[1]));
      vertical.push_back(std::abs(f[2]));
    }
    HandInteraction& hi = m.hand[h];
    hi.peak_force_N = in.r.hand[h].peak_force_N;
    hi.rms_force_N = in.r.hand[h].rms_force_N;
    hi.peak_force_rate_N_per_s = in.r.hand[h].peak_force_rate_N_per_s;
    hi.peak_horizontal_N = maxOf(horizontal);
    hi.rms_horizontal_N = detail::rms(horizontal);
    hi.peak_vertical_N = maxOf(vertical);
    hi.rms_vertical_N = detail::rms(vertical);
    hi.sustained_force_N = sustainedForce(in.f_norm[h], dt, kIsoTransientWindowS);
    m.peak_force_N = std::max(m.peak_force_N, hi.peak_force_N);
    m.sustained_force_N = std::max(m.sustained_force_N, hi.sustained_force_N);
  }
  m.iso_margin_quasi_static_N = kIsoHandQuasiStaticN - m.sustained_force_N;
  m.iso_margin_transient_N = kIsoHandTransientN - m.peak_force_N;
}

/// Robot hands in the world: the motion the follower's hands ride on.
void addRobotSmoothness(const MetricsInput& in, TrialMetrics& m) {
  if (in.frames.t.size() < 2) throw std::logic_error("computeMetrics: no robot frames recorded");
  std::array<Path, 2> paths;
  for (const auto& hw : in.frames.hand_W)
    for (std::size_t h = 0; h < 2; ++h) paths[h].push_back({hw[h][0], hw[h][1], hw[h][2]});
  calcSmoothness(in.frames.t, paths, in.rate, landedSteps(in.robot_steps), m.robot_hand_jerk_rms_m_s3, m.robot_hand_ldlj);
}

/// Work by the robot on the human: the force the robot's hand exerts (minus the F/T's
/// external force) times the hand's world displacement.
double calcWorkOnHuman(const MetricsInput& in) {
  double work = 0;
  for (std::size_t h = 0; h < 2; ++h)
    for (std::size_t i = 0; i + 1 < in.frames.t.size(); ++i) {
      const std::size_t k = indexAt(in.t, in.frames.t[i]);
      const SimTK::Vec3 f_W = in.frames.R_WB[i] * in.r.samples[k].robot.wrist_force_B[h];
      const SimTK::Vec3 dp = in.frames.hand_W[i + 1][h] - in.frames.hand_W[i][h];
      work += ~(-f_W) * dp;
    }
  return work;
}

/// The follower's steps against the robot's: the first follower lift-off (and that foot's next
/// landing) within each robot step's cycle, from the previous robot landing to the next lift-off.
struct FollowerWindow {
  int robot_index = 0, foot = -1;
  double liftoff = 0, landing = detail::kNaN;
};
std::vector<FollowerWindow> matchFollowerWindows(const std::vector<TrialEvent>& events,
                                                 const std::vector<RobotStep>& robot) {
  std::vector<FollowerWindow> out;
  for (std::size_t k = 0; k < robot.size(); ++k) {
    const double from = k ? robot[k - 1].landing : 0.0;
    const double to = k + 1 < robot.size() ? robot[k + 1].liftoff : std::numeric_limits<double>::infinity();
    for (const auto& e : events)
      if (e.actor == Actor::Human && e.kind == EventKind::Liftoff && e.t >= from && e.t < to) {
        FollowerWindow w{int(k), e.foot, e.t, detail::kNaN};
        for (const auto& l : events)
          if (l.actor == Actor::Human && l.kind == EventKind::Landing && l.t > e.t && l.foot == e.foot) {
            w.landing = l.t;
            break;
          }
        if (!std::isnan(w.landing)) out.push_back(w);
        break;
      }
  }
  return out;
}

/// Timing error and wrong steps: the follower should land with the robot, on the other foot.
void addFollowerTiming(const MetricsInput& in, const std::vector<FollowerWindow>& human, TrialMetrics& m) {
  double err = 0;
  int n_err = 0, wrong = 0;
  for (std::size_t k = 0; k < in.robot_steps.size(); ++k) {
    const RobotStep& rs = in.robot_steps[k];
    if (std::isnan(rs.landing)) continue;
    const auto it = std::find_if(human.begin(), human.end(), [&](const FollowerWindow& w) { return w.robot_index == int(k); });
    if (it == human.end() || it->foot == rs.foot) {
      ++wrong;
      continue;
    }
    err += std::abs(it->landing - rs.landing), ++n_err;
  }
  if (n_err) m.follower_timing_error_s = err / n_err;
  m.follower_wrong_steps = wrong;
}

/// The follower's hands, effort, the work on it, its steps' timing and the feet distance.
void addFollower(const MetricsInput& in, TrialMetrics& m) {
  const auto human = matchFollowerWindows(in.r.events, in.robot_steps);
  std::vector<Window> windows;
  for (const auto& w : human) windows.push_back({w.liftoff, w.landing});
  if (windows.empty()) windows = landedSteps(in.robot_steps);
  std::array<Path, 2> paths;
  std::vector<double> effort, feet;
  std::vector<SimTK::Vec2> com;
  for (std::size_t i = 0; i < in.r.samples.size(); ++i) {
    const FollowerSample& f = in.r.samples[i].follower.value();
    com.push_back(f.com);
    for (std::size_t h = 0; h < 2; ++h) paths[h].push_back({f.hand_G[h][0], f.hand_G[h][1], f.hand_G[h][2]});
    if (in.t[i] >= in.hold_end && in.t[i] <= in.stepping_end) effort.push_back(f.arm_effort_Nm);
    feet.push_back(f.feet_distance_m);
  }
  double jerk = 0;
  calcSmoothness(in.t, paths, in.rate, windows, jerk, m.human_hand_ldlj);
  m.human_hand_jerk_rms_m_s3 = jerk;
  m.human_hand_jerk_ratio = calcHandJerkRatio(in.t, paths, com, in.rate, windows);
  m.human_arm_effort_Nm = detail::rms(effort);
  m.work_on_human_J = calcWorkOnHuman(in);
  addFollowerTiming(in, human, m);
  m.min_feet_distance_m = feet.empty() ? 0.0 : *std::min_element(feet.begin(), feet.end());
}

bool hasFollowerSamples(const TrialResult& r) {
  return r.follower.present && !r.samples.empty() &&
         std::all_of(r.samples.begin(), r.samples.end(), [](const Sample& s) { return s.follower.has_value(); });
}

}  // namespace

TrialMetrics computeMetrics(const TrialResult& r, const TrialParams& p, const RobotFrames& frames) {
  const MetricsInput in = detail::makeMetricsInput(r, p, frames);
  const bool human = hasFollowerSamples(r);
  TrialMetrics m;
  m.partner = human ? "human" : "none";
  m.signals = r.signals;  // the label, for the tables; nothing reads it
  addHandInteraction(in, m);
  addRobotSmoothness(in, m);
  detail::addChannels(in, m);
  m.min_zmp_margin_m = r.min_zmp_margin_m;
  m.safety_stop = r.safety_stop;
  m.fell = r.fell;
  m.human_fell = r.follower.fell;
  m.robot_steps = r.robot_steps;
  if (human) {
    addFollower(in, m);
    m.comfort_terms = detail::calcComfortTerms(in, m.human_hand_jerk_ratio, m.safety_stop);
    m.comfort_proxy = detail::calcComfort(*m.comfort_terms, m.fell || m.human_fell);
    m.confidence_terms = detail::calcConfidenceTerms(in, m.confidence_proxy);
  }
  return m;
}

}  // namespace duet::experiments
