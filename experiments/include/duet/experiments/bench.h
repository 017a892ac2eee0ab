#pragma once
// The figures `duet bench` prints (README.md "Performance" records them).

#include <memory>

#include "duet/experiments/standing.h"
#include "duet/experiments/trial.h"

namespace duet::experiments {

struct BenchResult {
  double forward_dynamics_us = 0;   ///< one realize(Acceleration) of robot + contact, from Position
  double sensor_read_us = 0;        ///< one full sensor read (encoders, IMU, 4 F/T)
  StandingResult standing;          ///< 10 s at standing_period_s control, sensors read every tick
  StandingResult standing_fine;     ///< the same with a 10x smaller integration step
  double upper_body_tick_us = 0;    ///< one upper-body controller tick (both hands, 16 joints)
  TrialResult walk;                  ///< the 30-s robot-only box step
  TrialResult walk_fine;             ///< the same with a 10x smaller integration step
  TrialResult trial;                 ///< a coupled HW trial with the follower
  TrialResult trial_fine;            ///< the same with a 10x smaller integration step
  /// Real-time factors on the process's CPU time (processCpuSeconds), in the order above:
  /// what one core gives, whatever else the host runs (wall-clock ones vary with its load).
  double standing_cpu_rtf = 0, standing_fine_cpu_rtf = 0, walk_cpu_rtf = 0, walk_fine_cpu_rtf = 0,
         trial_cpu_rtf = 0, trial_fine_cpu_rtf = 0;
  double standing_period_s = 1e-3;  ///< standing's control period and step, s
  double walk_period_s = 0;         ///< the walk's and trial's: SimulationParams' default
};

/// The coupled standing hold `duet bench` times against its MuJoCo twin: the robot standing
/// (standingPosture's legs, the arms in the trial's open posture), the follower placed in the
/// open position holding its hands (the trial's partner parameters, seed 1), 2 ms step.
std::unique_ptr<coupling::CoSimulation> makeCoupledHold(std::shared_ptr<const robot::RobotModel> model);

/// CPU time of this process (all its threads; duet's runs use one), s.
double processCpuSeconds();

/// A timed run of a simulation.
struct TimedRun {
  double simulated_s = 0, wall_s = 0, real_time_factor = 0;
  double cpu_s = 0, cpu_real_time_factor = 0;  ///< on processCpuSeconds()
};
/// Advances `sim` for duration_s with the commands it holds (no robot controller; the
/// follower's controller ticks, as in every advance()).
TimedRun runHold(coupling::CoSimulation& sim, double duration_s);

/// Simbody's own cost of one step of a scene, nothing of duet's controllers, CPU s per step.
/// Each evaluation invalidates the Position stage (as an integration step does) and realizes
/// the Dynamics stage (every force element's forces included); then:
struct FloorTimes {
  double realize_s = 0;  ///< nothing more: the bound below which no change to duet's code goes
  double simbody_s = 0;  ///< Simbody's articulated-body solve of all the mobilities
  double duet_s = 0;     ///< CoSimulation::calcAccelerations (tree by tree), what duet runs
};
/// FloorTimes of `sim`'s scene, averaged over `steps` evaluations of its state as it is, on
/// the process's CPU time.
FloorTimes timeSimbodyFloor(coupling::CoSimulation& sim, int steps = 2000);

/// `walk_s` <= 0 skips the walking figures, `trial_s` <= 0 the coupled trial's.
BenchResult runBench(std::shared_ptr<const robot::RobotModel> model, double duration_s = 10.0,
                     double walk_s = 30.0, double trial_s = 30.0);

}  // namespace duet::experiments
