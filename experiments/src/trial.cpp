#include "duet/experiments/trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "duet/experiments/interrupt.h"
#include "duet/input_error.h"
#include "follower_recorder.h"
#include "robot_recorder.h"
#include "trial_cues.h"
#include "trial_geometry.h"

namespace duet::experiments {

using robot::ReemcNames;
using SimTK::Vec3;

/// Half the stance width: each sole's lateral offset from the feet's midpoint, m.

std::vector<double> openArmPosture() {
  std::vector<double> q(ReemcNames::joints().size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::string n = ReemcNames::joints()[i];
    if (n == "arm_left_4_joint" || n == "arm_right_4_joint") q[i] = SimTK::Pi / 2;
  }
  return q;
}

robot::FootstepPlan makeWalkPlan(const TrialParams& p) {
  const auto& g = p.walking.gait;
  if (!p.footsteps.empty()) {
    return robot::FootstepPlan(robot::FootPose{{0, robot::kHipHalfSpacing_m}, 0}, robot::FootPose{{0, -robot::kHipHalfSpacing_m}, 0},
                               p.footsteps, g, p.walking.limits);
  }
  if (!(p.duration_s > 0)) throw InputError("--duration: must be > 0");
  const int n = p.num_steps >= 0 ? p.num_steps : int(std::floor(p.duration_s / g.step_s + 1e-9));
  return robot::FootstepPlan::boxStep(n, robot::kHipHalfSpacing_m, g, p.walking.limits);
}

robot::LeadingSchedule makeTrialSchedule(const TrialParams& p) {
  const auto& g = p.walking.gait;
  const int n = std::max(1, int(std::ceil(p.duration_s / g.step_s)));
  robot::LeadingSchedule s = robot::scheduleBoxStep(n, *p.leading, g, p.walking.limits);
  const double t_end = g.start_hold_s + p.duration_s + 1e-9;
  std::size_t keep = 0;
  while (keep < s.plan.steps().size() && s.plan.steps()[keep].t_landing <= t_end) ++keep;
  if (keep < s.plan.steps().size()) s.plan.stopAfter(s.plan.steps()[keep].t_start - 1e-9);
  s.cues.resize(s.plan.steps().size());
  return s;
}

void validateTrialParams(const TrialParams& p) {
  if (!(p.duration_s > 0)) failInput("trial.duration_s", formatNumber(p.duration_s) + " s must be > 0");
  if (p.leading) p.leading->validate();
  p.controller.validate();
  p.posture.validate();
  if (!(p.safety_deflection_m > 0) || !std::isfinite(p.safety_deflection_m))
    failInput("safety.deflection_m", formatNumber(p.safety_deflection_m) + " m must be > 0");
  // The plan's own checks (step timing, speech rate) run here too, before anything is written.
  if (p.leading) makeTrialSchedule(p);
}

namespace {

/// The standing posture a trial starts from: legs by IK for the pelvis upright at the walking
/// height over the feet's midpoint, arms in the open position's starting guess.
std::vector<double> calcInitialPosture(const robot::Robot& robot, const TrialParams& p) {
  std::vector<double> q = openArmPosture();
  const robot::LegGeometry leg = robot::LegGeometry::fromRobot(robot);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, p.walking.pelvis_height_m);
  for (int side = 0; side < 2; ++side) {
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(0, side == 0 ? robot::kHipHalfSpacing_m : -robot::kHipHalfSpacing_m, 0);
    Eigen::Matrix<double, 6, 1> qs;
    if (!robot::solveLegIk(leg, side, X_WB, X_WS, qs))
      throw InputError("walking.pelvis_height_m: " + std::to_string(p.walking.pelvis_height_m) +
                       " m is out of the legs' reach");
    for (int j = 0; j < 6; ++j) q[robot.jointIndex(ReemcNames::leg_joints[side][j])] = qs[j];
  }
  return q;
}

/// Sets the external forces whose window opened or closed at t; forces on one link add up
/// (setExternalForce replaces per link).
void applyForces(coupling::CoSimulation& sim, const std::vector<TimedForce>& forces, double t,
                 std::vector<bool>& active) {
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const bool on = t >= forces[i].t_start && t < forces[i].t_end;
    if (on == active[i]) continue;
    active[i] = on;
    Vec3 f(0);
    for (std::size_t j = 0; j < forces.size(); ++j)
      if (active[j] && forces[j].link == forces[i].link) f += forces[j].f_G;
    sim.setExternalForce(forces[i].link, forces[i].p_L, f);
  }
}

/// The upper body without leading: the open posture held, plus the torso yaw and elbow sweeps
/// at the step rate (one swing per step).
class UpperBodySweep {
 public:
  UpperBodySweep(const coupling::CoSimulation& sim, const TrialParams& p)
      : p_(p), q_rest_(sim.robot().commands()), w_(2 * SimTK::Pi / (2 * p.walking.gait.step_s)) {
    torso_yaw_ = sim.robot().jointIndex(robot::ReemcNames::torso_yaw_joint);
    elbows_[0] = sim.robot().jointIndex("arm_left_4_joint");
    elbows_[1] = sim.robot().jointIndex("arm_right_4_joint");
  }
  void tick(double t, std::vector<double>& q_c, std::vector<double>& qdot_c) const {
    const double phase = std::sin(w_ * t);
    q_c[torso_yaw_] = q_rest_[torso_yaw_] + p_.torso_yaw_amplitude_rad * phase;
    qdot_c[torso_yaw_] = p_.torso_yaw_amplitude_rad * w_ * std::cos(w_ * t);
    for (int e : elbows_) {
      q_c[e] = q_rest_[e] + p_.elbow_amplitude_rad * phase;
      qdot_c[e] = p_.elbow_amplitude_rad * w_ * std::cos(w_ * t);
    }
  }

 private:
  const TrialParams& p_;
  const std::vector<double> q_rest_;
  const double w_;  ///< rad/s
  int torso_yaw_ = 0, elbows_[2] = {0, 0};
};

/// The checks runTrial makes before it builds anything.
void checkRunnable(const TrialParams& p) {
  if (!(p.sample_rate_hz > 0)) throw InputError("sample rate must be > 0");
  if (!(p.safety_deflection_m > 0) || !std::isfinite(p.safety_deflection_m))
    throw InputError("safety.deflection_m: " + std::to_string(p.safety_deflection_m) + " m must be > 0");
  if (p.leading) p.controller.validate();
  p.posture.validate();
  if (p.on_frame && !(p.frame_rate_hz > 0)) throw InputError("frame rate must be > 0");
}

/// The co-simulation's parameters: the follower's seed and pattern come from the trial.
coupling::SimulationParams makeSimulationParams(const TrialParams& p) {
  coupling::SimulationParams sim_params = p.sim;
  if (p.with_partner) {
    sim_params.partner = p.partner;
    sim_params.partner->seed = unsigned(p.seed);
    sim_params.partner->pattern = coupling::followerBoxStep();
  }
  return sim_params;
}

/// Everything a running trial holds: the simulation, the controllers and the recorders.
struct TrialRun {
  TrialRun(std::shared_ptr<const robot::RobotModel> model, const TrialParams& p, robot::LeadingSchedule schedule,
           TrialResult& r)
      : p(p), r(r), sim(std::move(model), makeSimulationParams(p)) {
    for (const auto& f : p.forces) sim.robot().built().link(f.link);  // unknown link -> InputError
    // Arms in the open position (palms up, forearms forward), held by position without
    // leading and by the upper-body controller with it.
    sim.placeStanding(robot::solveOpenPosture(sim.robot(), p.posture, calcInitialPosture(sim.robot(), p)));
    wc = std::make_unique<robot::WalkingController>(sim.robot(), schedule.plan, p.walking, sim.getState());
    r.schedule = std::move(schedule);
    if (p.leading) r.signals = p.leading->signals.name();
    r.com_height_m = wc->comHeight();
    robot_recorder = std::make_unique<detail::RobotRecorder>(sim, *wc, r);
    if (p.leading) cues = std::make_unique<detail::TrialCues>(sim, *wc, p, r.schedule->cues, r);
    else sweep = std::make_unique<UpperBodySweep>(sim, p);
    if (sim.partner()) follower = std::make_unique<detail::FollowerRecorder>(sim, p, r);
    q_c = sim.robot().commands();
    qdot_c.assign(q_c.size(), 0.0);
    active_forces.assign(p.forces.size(), false);
  }

  /// One control tick's controllers and recorders (inside CoSimulation::advance).
  void control(const robot::RobotSensors& sensors, bool sample) {
    const double dt = p.sim.control_period_s;
    wc->update(sim.getState(), sensors, q_c, qdot_c);
    if (cues) cues->tick(sensors, q_c, qdot_c);
    else sweep->tick(sensors.t, q_c, qdot_c);
    sim.setCommands(q_c, qdot_c);
    meter.tick(sensors, dt);
    robot_recorder->tick(sensors, sample);
    if (follower) follower->tick(dt, sample);
    if (p.on_sample && sample) p.on_sample(sim);
    checkRobotFall(sensors.t);
  }

  void checkRobotFall(double t) {
    const SimTK::Transform X_WB = sim.robot().findLinkTransformInGround(sim.getState(), ReemcNames::base);
    if (detail::calcTrunkTilt(X_WB.R()) > p.fall_tilt_rad || X_WB.p()[2] < p.fall_base_height_m) {
      r.fell = true;
      r.fall_time_s = t;
      TrialEvent e = makeEvent(t, Actor::Robot, EventKind::Fall);
      r.events.push_back(e);
    }
  }

  /// The run's end: the recorders' figures and the cues' mean lead.
  void finish() {
    robot_recorder->finish();
    std::map<int, double> cue_onset_s;  // the speech starts with or after the cue
    for (const auto& c : r.schedule->cues) cue_onset_s[c.step_index] = c.cue_onset_s;
    if (follower) follower->finish(wc->plan(), sim.time(), cue_onset_s);
    r.hand = meter.calcFigures();
    double sum = 0;
    int n = 0;
    for (const auto& c : r.schedule->cues)
      if (std::size_t(c.step_index) < wc->plan().steps().size()) {
        sum += wc->plan().steps()[std::size_t(c.step_index)].t_liftoff - c.cue_onset_s;
        ++n;
      }
    r.cue_lead_time_s = n ? sum / n : 0;
    r.duration_s = sim.time();
    std::stable_sort(r.events.begin(), r.events.end(),
                     [](const TrialEvent& a, const TrialEvent& b) { return a.t < b.t; });
  }

  const TrialParams& p;
  TrialResult& r;
  coupling::CoSimulation sim;
  std::unique_ptr<robot::WalkingController> wc;
  std::unique_ptr<detail::RobotRecorder> robot_recorder;
  std::unique_ptr<detail::TrialCues> cues;
  std::unique_ptr<UpperBodySweep> sweep;
  std::unique_ptr<detail::FollowerRecorder> follower;
  detail::HandForceMeter meter;
  std::vector<double> q_c, qdot_c;
  std::vector<bool> active_forces;
};

}  // namespace

TrialResult runTrial(std::shared_ptr<const robot::RobotModel> model, const TrialParams& p,
                     const std::function<void(double)>& progress) {
  checkRunnable(p);
  robot::LeadingSchedule schedule =
      p.leading ? makeTrialSchedule(p) : robot::LeadingSchedule{makeWalkPlan(p), {}};
  TrialResult r;
  TrialRun run(std::move(model), p, std::move(schedule), r);
  coupling::CoSimulation& sim = run.sim;
  const double dt = p.sim.control_period_s;
  const double t_end = run.wc->plan().endTime();
  const long ticks = std::lround(t_end / dt);
  const long sample_every = std::max(1L, std::lround(1.0 / (p.sample_rate_hz * dt)));
  const double frame_period = p.on_frame ? 1.0 / p.frame_rate_hz : 0;
  long frames = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < ticks && !r.fell && !r.follower.fell && sim.time() < run.wc->plan().endTime(); ++k) {
    throwIfInterrupted();  // SIGINT/SIGTERM (interrupt.h): stop within one control period
    applyForces(sim, p.forces, sim.time(), run.active_forces);
    sim.advance([&](const robot::RobotSensors& sensors) { run.control(sensors, k % sample_every == 0); });
    // Frame n shows time n / fps; a tick ends on it when it is within half a tick.
    while (p.on_frame && frames * frame_period <= sim.time() + 0.5 * dt) {
      p.on_frame(sim);
      ++frames;
    }
    if (progress && ticks >= 100 && k % (ticks / 100) == 0) progress(double(k) / ticks);
  }
  run.finish();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.real_time_factor = r.duration_s / r.wall_time_s;
  return r;
}

}  // namespace duet::experiments
