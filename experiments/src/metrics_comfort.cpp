// The follower's comfort (docs/metrics.md "comfort"): what its body goes through, each term a
// ratio x >= 0 of a stimulus to the follower's own reference (or a cited scale), worth
// 1/(1 + x). Nothing here knows which signals led the trial.
#include <algorithm>
#include <cmath>
#include <limits>

#include "metrics_internal.h"

namespace duet::experiments::detail {

namespace {

/// Ankle strategy's reach: a capture-point error up to ~2 cm is corrected without a step
/// (Hof, Vermerris & Gjaltema 2010, J Exp Biol 213:2655).
constexpr double kAnkleStrategyReach_m = 0.02;
/// ... within about 200 ms of a push (the ankle strategy's response, Hof et al. 2010).
constexpr double kAnkleStrategyTime_s = 0.2;
/// The box step's period, one step per second (method.md §5): the timing impulse's time scale.
constexpr double kStepPeriod_s = 1.0;

double forceOn(const FollowerSample& f, std::size_t h) { return f.hand_force_G[h].norm(); }

/// The follower's own hold force per hand: mean |f| over the start hold.
std::array<double, 2> calcFollowerHold(const MetricsInput& in) {
  std::array<double, 2> hold{0, 0};
  long n = 0;
  for (std::size_t i = 0; i < in.t.size(); ++i)
    if (in.t[i] >= in.hold_start && in.t[i] < in.hold_end) {
      for (std::size_t h = 0; h < 2; ++h) hold[h] += forceOn(*in.r.samples[i].follower, h);
      ++n;
    }
  if (n)
    for (double& f : hold) f /= double(n);
  return hold;
}

bool inStepping(const MetricsInput& in, std::size_t i) { return in.t[i] >= in.hold_end && in.t[i] <= in.stepping_end; }

void calcForceTerm(const MetricsInput& in, ComfortTerms& c) {
  double x_sum = 0;
  int hands = 0;
  for (std::size_t h = 0; h < 2; ++h) {
    double sq = 0, f_sq = 0;
    long n = 0;
    for (std::size_t i = 0; i < in.t.size(); ++i)
      if (inStepping(in, i)) {
        const double f = forceOn(*in.r.samples[i].follower, h);
        f_sq += f * f;
        if (c.hold_force_N[h] > 0) sq += std::pow(std::max(0.0, f - c.hold_force_N[h]) / c.hold_force_N[h], 2);
        ++n;
      }
    if (!n) continue;
    c.stepping_rms_force_N[h] = std::sqrt(f_sq / double(n));
    if (c.hold_force_N[h] > 0) x_sum += std::sqrt(sq / double(n)), ++hands;
  }
  if (hands) c.force.x = x_sum / hands;
}

/// E = mean|tau| + c mean|dtau/dt| over the samples `in_window` selects (N m).
template <class Select>
std::optional<double> calcEffort(const std::vector<double>& tau, const std::vector<double>& rate, Select in_window) {
  double abs_tau = 0, abs_rate = 0;
  long n = 0;
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (in_window(i)) abs_tau += std::abs(tau[i]), abs_rate += std::abs(rate[i]), ++n;
  if (!n) return std::nullopt;
  return abs_tau / double(n) + kTorqueRateCost_s * abs_rate / double(n);
}

void calcEffortTerm(const MetricsInput& in, ComfortTerms& c) {
  const std::vector<double> tau = column(in.r.samples, [](const Sample& s) { return s.follower->arm_effort_Nm; });
  if (tau.size() < 2) return;
  const std::vector<double> rate = derivative(lowPassZeroPhase(tau, in.rate, kSmoothingCutoffHz), 1 / in.rate);
  c.effort_hold_Nm = calcEffort(tau, rate, [&](std::size_t i) { return in.t[i] >= in.hold_start && in.t[i] < in.hold_end; });
  c.effort_stepping_Nm = calcEffort(tau, rate, [&](std::size_t i) { return inStepping(in, i); });
  if (c.effort_hold_Nm && c.effort_stepping_Nm && *c.effort_hold_Nm > 0)
    c.effort.x = std::max(0.0, *c.effort_stepping_Nm - *c.effort_hold_Nm) / *c.effort_hold_Nm;
}

void calcWorkTerm(const MetricsInput& in, ComfortTerms& c) {
  const std::size_t steps = in.robot_steps.size();
  double length = 0;
  int n_length = 0;
  for (const auto& s : in.robot_steps)
    if (std::isfinite(s.length_m)) length += s.length_m, ++n_length;
  double w_plus = 0;
  for (std::size_t i = 0; i + 1 < in.t.size(); ++i) {
    if (!inStepping(in, i)) continue;
    const FollowerSample &f = *in.r.samples[i].follower, &g = *in.r.samples[i + 1].follower;
    for (std::size_t h = 0; h < 2; ++h) w_plus += std::max(0.0, ~f.hand_force_G[h] * (g.hand_G[h] - f.hand_G[h]));
  }
  if (!steps) return;
  c.positive_work_per_step_J = w_plus / double(steps);
  if (n_length) c.step_length_m = length / n_length;
  const double hold = c.hold_force_N[0] + c.hold_force_N[1];
  if (c.step_length_m && *c.step_length_m > 0 && hold > 0)
    c.work.x = *c.positive_work_per_step_J / (hold * *c.step_length_m);
}

/// The follower's own capture-point tracking error (descriptive: it includes the jumps of the
/// plan at its decisions, which are its own re-planning, not a push).
void calcDcmError(const MetricsInput& in, ComfortTerms& c) {
  bool recorded = false;
  double worst = 0;
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    const FollowerSample& f = *in.r.samples[i].follower;
    if (f.dcm.norm() > 0 || f.dcm_ref.norm() > 0) recorded = true;
    if (inStepping(in, i)) worst = std::max(worst, (f.dcm - f.dcm_ref).norm());
  }
  if (recorded) c.max_dcm_error_m = worst;
}

/// The hands' push on the capture point: with a horizontal external force F on a linear
/// inverted pendulum the capture point xi = x + xdot/omega drifts at F/(m omega) (Hof, Gazendam
/// & Sinke 2005; Pratt et al. 2006). The drift the hands' force beyond the hold (vector sum,
/// horizontal) causes within one ankle-strategy response, the largest over the stepping time,
/// over the ~2 cm that strategy corrects without a step.
void calcBalanceTerm(const MetricsInput& in, ComfortTerms& c) {
  if (in.t.size() < 2 || !(in.follower_mass_kg > 0)) return;
  // omega from the pelvis height at the start: the body's COM sits within a few cm of the hip
  // joints when standing (de Leva 1996: COM at ~0.55 of stature, hips ~0.53).
  const double z = in.r.samples.front().follower->pelvis_z;
  if (!(z > 0)) return;
  const double omega = std::sqrt(9.81 / z);
  Eigen::Vector2d hold = Eigen::Vector2d::Zero();
  long n_hold = 0;
  std::vector<Eigen::Vector2d> push(in.t.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    const FollowerSample& f = *in.r.samples[i].follower;
    push[i] = Eigen::Vector2d(f.hand_force_G[0][0] + f.hand_force_G[1][0], f.hand_force_G[0][1] + f.hand_force_G[1][1]);
    if (in.t[i] >= in.hold_start && in.t[i] < in.hold_end) hold += push[i], ++n_hold;
  }
  if (n_hold) hold /= double(n_hold);
  const double dt = 1 / in.rate;
  const std::size_t window = std::max<std::size_t>(1, std::size_t(std::lround(kAnkleStrategyTime_s * in.rate)));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();  // running integral over the last `window` samples
  double worst = 0;
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    const bool stepping = inStepping(in, i);
    sum += stepping ? Eigen::Vector2d(push[i] - hold) : Eigen::Vector2d::Zero();
    if (i >= window && inStepping(in, i - window)) sum -= push[i - window] - hold;
    worst = std::max(worst, sum.norm() * dt / (in.follower_mass_kg * omega));
  }
  c.hand_push_dcm_m = worst;
  c.balance.x = worst / kAnkleStrategyReach_m;
}

/// The follower's swing intervals and, per robot step, its lift-off to the follower's decision
/// for it (to the robot's landing when the follower never answered).
std::vector<std::pair<double, double>> findConflictIntervals(const MetricsInput& in) {
  std::vector<std::pair<double, double>> iv;
  const auto& ev = in.r.events;
  for (std::size_t k = 0; k < ev.size(); ++k) {
    if (ev[k].actor != Actor::Human || ev[k].kind != EventKind::Liftoff) continue;
    double end = in.stepping_end;
    for (std::size_t j = k + 1; j < ev.size(); ++j)
      if (ev[j].actor == Actor::Human && ev[j].kind == EventKind::Landing && ev[j].foot == ev[k].foot) {
        end = ev[j].t;
        break;
      }
    iv.emplace_back(ev[k].t, end);
  }
  const auto steps = findFollowerSteps(ev);
  const auto match = matchToRobot(steps, in.robot_steps);
  for (std::size_t k = 0; k < in.robot_steps.size(); ++k) {
    const RobotStep& s = in.robot_steps[k];
    const double landing = std::isnan(s.landing) ? in.stepping_end : s.landing;
    const double decided = match[k] >= 0 ? steps[std::size_t(match[k])].t_decision : landing;
    if (decided > s.liftoff) iv.emplace_back(s.liftoff, decided);
  }
  return iv;
}

void calcTimingTerm(const MetricsInput& in, ComfortTerms& c) {
  const std::size_t steps = in.robot_steps.size();
  const double hold = c.hold_force_N[0] + c.hold_force_N[1];
  if (!steps || in.t.size() < 2) return;
  const auto iv = findConflictIntervals(in);
  const double dt = 1 / in.rate;
  double impulse = 0;
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    const double t = in.t[i];
    if (!inStepping(in, i) ||
        std::none_of(iv.begin(), iv.end(), [t](const auto& w) { return t >= w.first && t < w.second; }))
      continue;
    for (std::size_t h = 0; h < 2; ++h) impulse += dt * std::max(0.0, forceOn(*in.r.samples[i].follower, h) - c.hold_force_N[h]);
  }
  c.timing_impulse_per_step_Ns = impulse / double(steps);
  if (hold > 0) c.timing.x = *c.timing_impulse_per_step_Ns / (hold * kStepPeriod_s);
}

}  // namespace

ComfortTerms calcComfortTerms(const MetricsInput& in, std::optional<double> hand_jerk_ratio, bool safety_stop) {
  ComfortTerms c;
  c.hold_force_N = calcFollowerHold(in);
  calcForceTerm(in, c);
  // The jerk imposed on the hands beyond that of the follower's own smooth movement.
  if (hand_jerk_ratio) c.smoothness.x = std::max(0.0, *hand_jerk_ratio - 1);
  calcEffortTerm(in, c);
  calcWorkTerm(in, c);
  calcDcmError(in, c);
  calcBalanceTerm(in, c);
  calcTimingTerm(in, c);
  // The robot stopped the dance (its hand was deflected past safety.deflection_m): an
  // interruption the follower lives through, one term among the others (x = 0 or infinite).
  c.interruption.x = safety_stop ? std::numeric_limits<double>::infinity() : 0.0;
  return c;
}

std::optional<double> calcComfort(const ComfortTerms& c, bool fell) {
  if (fell) return 0.0;
  double sum = 0;
  int n = 0;
  for (const ComfortTerm* t : c.all())
    if (const auto v = t->value()) sum += *v, ++n;
  if (!n) return std::nullopt;
  return sum / n;
}

}  // namespace duet::experiments::detail
