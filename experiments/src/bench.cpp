#include "duet/experiments/bench.h"

#include "duet/experiments/config.h"

#include <chrono>
#include <cmath>
#include <ctime>

#include "duet/robot/open_posture.h"
#include "duet/robot/upper_body_task.h"

namespace duet::experiments {
namespace {

template <class F>
double timeMicroseconds(int repetitions, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repetitions; ++i) f();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
         repetitions;
}

}  // namespace

std::unique_ptr<coupling::CoSimulation> makeCoupledHold(std::shared_ptr<const robot::RobotModel> model) {
  const TrialParams t = defaultTrialParams();
  coupling::SimulationParams p = t.sim;
  p.partner = t.partner;
  p.partner->seed = 1;
  p.partner->pattern = coupling::followerBoxStep();
  auto sim = std::make_unique<coupling::CoSimulation>(model, p);
  sim->placeStanding(robot::solveOpenPosture(sim->robot(), t.posture, standingPosture()));
  return sim;
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

TimedRun runHold(coupling::CoSimulation& sim, double duration_s) {
  const long ticks = std::lround(duration_s / sim.params().control_period_s);
  const double t0 = sim.time(), cpu0 = processCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < ticks; ++k) sim.advance();
  TimedRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_s = processCpuSeconds() - cpu0;
  r.simulated_s = sim.time() - t0;
  r.real_time_factor = r.simulated_s / r.wall_s;
  r.cpu_real_time_factor = r.simulated_s / r.cpu_s;
  return r;
}

FloorTimes timeSimbodyFloor(coupling::CoSimulation& sim, int steps) {
  SimTK::State& s = sim.updState();
  const SimTK::MultibodySystem& system = sim.system();
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  auto cpuPerStep = [&](auto&& solve) {
    const double cpu0 = processCpuSeconds();
    for (int i = 0; i < steps; ++i) {
      s.updQ()[0] += 0;  // invalidates Position and above, as an integration step does
      system.realize(s, SimTK::Stage::Dynamics);
      solve();
    }
    return (processCpuSeconds() - cpu0) / steps;
  };
  FloorTimes t;
  t.realize_s = cpuPerStep([] {});
  t.simbody_s = cpuPerStep([&] {
    sim.matter().calcAccelerationIgnoringConstraints(s, system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                     system.getRigidBodyForces(s, SimTK::Stage::Dynamics),
                                                     udot, A_GB);
  });
  t.duet_s = cpuPerStep([&] { sim.calcAccelerations(s, udot, A_GB); });
  return t;
}

BenchResult runBench(std::shared_ptr<const robot::RobotModel> model, double duration_s,
                     double walk_s, double trial_s) {
  BenchResult b;
  coupling::CoSimulation sim(model);
  sim.placeStanding(standingPosture());
  SimTK::State& s = sim.updState();
  const auto& system = sim.system();
  const int n = 2000;
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  // One evaluation as CoSimulation::evaluate does it with the robot alone: realize Dynamics,
  // then Robot::calcAccelerations (Newton-Euler for the free base; Simbody's articulated-body
  // solve costs about twice as much on Debian's Simbody).
  b.forward_dynamics_us = timeMicroseconds(n, [&] {
    s.updQ()[0] += 0;  // invalidates Position and above, as an integration step does
    system.realize(s, SimTK::Stage::Dynamics);
    sim.robot().calcAccelerations(s, system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                  system.getRigidBodyForces(s, SimTK::Stage::Dynamics), udot, A_GB);
  });
  {
    robot::UpperBodyTask task(sim.robot(), robot::UpperBodyParams::reemcDefaults(), s,
                              sim.params().control_period_s);
    const robot::RobotSensors sensors = sim.robot().readSensors(s, A_GB);
    std::vector<double> q_c = sim.robot().commands(), qdot_c(q_c.size(), 0.0);
    b.upper_body_tick_us = timeMicroseconds(n, [&] { task.update(s, sensors, q_c, qdot_c); });
  }
  volatile double sink = 0;
  b.sensor_read_us =
      timeMicroseconds(n, [&] { sink = sink + sim.robot().readSensors(s, A_GB).q[0]; });

  StandingParams p;
  p.duration_s = duration_s;
  p.sim.control_period_s = b.standing_period_s;
  b.walk_period_s = coupling::SimulationParams().control_period_s;
  // Each run's real-time factor on CPU time too: simulated time over the run's CPU seconds
  // (setup included, as in the runs' own wall-clock figures).
  auto cpuRtf = [](double simulated_s, double cpu0) { return simulated_s / (processCpuSeconds() - cpu0); };
  double cpu0 = processCpuSeconds();
  b.standing = runStanding(model, p);
  b.standing_cpu_rtf = cpuRtf(b.standing.duration_s, cpu0);
  p.sim.substeps = 10;
  cpu0 = processCpuSeconds();
  b.standing_fine = runStanding(model, p);
  b.standing_fine_cpu_rtf = cpuRtf(b.standing_fine.duration_s, cpu0);
  if (walk_s > 0) {
    TrialParams w;
    w.duration_s = walk_s;
    cpu0 = processCpuSeconds();
    b.walk = runTrial(model, w);
    b.walk_cpu_rtf = cpuRtf(b.walk.duration_s, cpu0);
    w.sim.substeps = 10;
    cpu0 = processCpuSeconds();
    b.walk_fine = runTrial(model, w);
    b.walk_fine_cpu_rtf = cpuRtf(b.walk_fine.duration_s, cpu0);
  }
  if (trial_s > 0) {
    TrialParams t = defaultTrialParams();
    t.leading->signals = robot::SignalSet::parse("HW");
    t.with_partner = true;
    t.duration_s = trial_s;
    cpu0 = processCpuSeconds();
    b.trial = runTrial(model, t);
    b.trial_cpu_rtf = cpuRtf(b.trial.duration_s, cpu0);
    t.sim.substeps = 10;
    cpu0 = processCpuSeconds();
    b.trial_fine = runTrial(model, t);
    b.trial_fine_cpu_rtf = cpuRtf(b.trial_fine.duration_s, cpu0);
  }
  return b;
}

}  // namespace duet::experiments
