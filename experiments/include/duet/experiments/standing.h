#pragma once
// The robot standing alone on the ground, commanded to hold a posture: the foundation check of
// contact, servos and sensors, and the scenario `duet bench` times.

#include <functional>
#include <memory>
#include <vector>

#include "duet/coupling/simulation.h"
#include "duet/robot/robot.h"

namespace duet::experiments {

/// Knees slightly bent: hip pitch -0.3, knee 0.6, ankle pitch -0.3 rad (soles stay level),
/// everything else at zero. Encoder order.
std::vector<double> standingPosture();

struct StandingParams {
  double duration_s = 10.0;
  coupling::SimulationParams sim;
  bool read_sensors = true;  ///< read every sensor each control tick, as a controller would
};

struct StandingResult {
  double duration_s = 0;
  double mass_kg = 0;
  SimTK::Vec3 base_start_m{0}, base_end_m{0};  ///< world
  double base_drift_m = 0;                     ///< |base_end - base_start|
  double ankle_fz_sum_N = 0;                   ///< mean of the two ankle sensors' external Fz, last second
  double contact_fz_sum_N = 0;                 ///< the same from the contact model directly
  double imu_specific_force_m_s2 = 0;          ///< norm, mean over the last second
  double max_servo_torque_ratio = 0;           ///< max |tau| / effort limit over the run
  double max_trunk_tilt_rad = 0;
  double wall_time_s = 0;
  double real_time_factor = 0;                 ///< simulated / wall time
};

/// Runs the standing scenario. `progress(fraction)` is called about 10 times per run.
StandingResult runStanding(std::shared_ptr<const robot::RobotModel> model,
                           const StandingParams& params = {},
                           const std::function<void(double)>& progress = {});

}  // namespace duet::experiments
