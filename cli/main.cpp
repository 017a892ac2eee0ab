// duet: the command line. Exit codes: 0 success, 1 runtime failure, 2 bad input.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <string>

#include "duet/experiments/bench.h"
#include "duet/experiments/standing.h"
#include "duet/constants.h"
#include "duet/input_error.h"
#include "duet/robot/robot.h"

namespace {

using nlohmann::json;

json vec(const SimTK::Vec3& v) { return json::array({v[0], v[1], v[2]}); }

struct ModelOptions {
  std::string urdf = duet::robot::defaultRobotUrdf();
  std::string mass_model = "paper";
};

void addModelOptions(CLI::App* cmd, ModelOptions& o) {
  cmd->add_option("--urdf", o.urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o.mass_model,
                  "paper: the study's 76 kg; urdf: the description's 68.63 kg")
      ->capture_default_str();
}

std::shared_ptr<const duet::robot::RobotModel> loadModel(const ModelOptions& o) {
  return duet::robot::RobotModel::load(o.urdf, duet::robot::parseMassModel(o.mass_model));
}

int runModel(const ModelOptions& o, bool as_json) {
  const auto summary = duet::robot::calcModelSummary(loadModel(o));
  json j;
  j["total_mass_kg"] = summary.total_mass_kg;
  j["com_zero_pose_m"] = vec(summary.com_zero_pose_m);
  j["joints"] = json::array();
  for (const auto& jm : summary.joints)
    j["joints"].push_back({{"name", jm.name}, {"lower", jm.lower}, {"upper", jm.upper},
                           {"velocity", jm.velocity}, {"effort", jm.effort}});
  for (const auto& [name, p] : summary.frames) j["frames"][name] = vec(p);
  if (as_json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "mass " << summary.total_mass_kg << " kg, " << summary.joints.size()
              << " joints, zero-pose COM " << j["com_zero_pose_m"].dump() << " m (base frame)\n";
  }
  return 0;
}

json standingJson(const duet::experiments::StandingResult& r) {
  return {{"duration_s", r.duration_s},
          {"mass_kg", r.mass_kg},
          {"base_drift_m", r.base_drift_m},
          {"ankle_fz_sum_N", r.ankle_fz_sum_N},
          {"weight_N", r.mass_kg * duet::kGravity},
          {"contact_fz_sum_N", r.contact_fz_sum_N},
          {"imu_specific_force_m_s2", r.imu_specific_force_m_s2},
          {"max_servo_torque_ratio", r.max_servo_torque_ratio},
          {"max_trunk_tilt_rad", r.max_trunk_tilt_rad},
          {"run", {{"wall_time_s", r.wall_time_s}, {"real_time_factor", r.real_time_factor}}}};
}

int runStand(const ModelOptions& o, double duration) {
  if (!(duration > 0)) throw duet::InputError("--duration: " + std::to_string(duration) + " must be > 0");
  duet::experiments::StandingParams p;
  p.duration_s = duration;
  const auto r = duet::experiments::runStanding(loadModel(o), p, [](double f) {
    std::cerr << "\rstanding " << int(100 * f) << "%" << std::flush;
  });
  std::cerr << "\rstanding 100%\n";
  std::cout << standingJson(r).dump(2) << "\n";
  return 0;
}

double relativeChange(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-12); }

int runBench(const ModelOptions& o, double duration) {
  const auto b = duet::experiments::runBench(loadModel(o), duration);
  const auto& s = b.standing;
  const auto& f = b.standing_fine;
  std::cout << "forward dynamics (robot + ground contact)  " << b.forward_dynamics_us << " us\n"
            << "sensor read (encoders, IMU, 4 F/T)         " << b.sensor_read_us << " us\n"
            << "standing " << s.duration_s << " s at 1 kHz control, step "
            << s.duration_s / (s.duration_s * 1000) * 1e3 << " ms\n"
            << "  real-time factor                         " << s.real_time_factor << "x\n"
            << "  base drift                               " << s.base_drift_m * 1e3 << " mm\n"
            << "  ankle Fz sum / weight                    " << s.ankle_fz_sum_N / (s.mass_kg * duet::kGravity) << "\n"
            << "same with a 10x smaller step (0.1 ms)\n"
            << "  real-time factor                         " << f.real_time_factor << "x\n"
            << "  base drift                               " << f.base_drift_m * 1e3 << " mm\n"
            << "  change of ankle Fz sum                   " << 100 * relativeChange(s.ankle_fz_sum_N, f.ankle_fz_sum_N) << " %\n"
            << "  change of base end position              " << (s.base_end_m - f.base_end_m).norm() * 1e3 << " mm\n"
            << "  change of IMU specific force             " << 100 * relativeChange(s.imu_specific_force_m_s2, f.imu_specific_force_m_s2) << " %\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"duet: co-simulation of REEM-C leading a human partner through a box step"};
  app.require_subcommand(1);
  ModelOptions model_options;

  auto* model = app.add_subcommand("model", "load and check a robot model, print its summary");
  addModelOptions(model, model_options);
  bool as_json = false;
  model->add_flag("--json", as_json, "print the summary as JSON");

  auto* stand = app.add_subcommand("stand", "the robot stands on the ground holding a posture");
  addModelOptions(stand, model_options);
  double duration = 10.0;
  stand->add_option("--duration", duration, "simulated seconds")->capture_default_str();

  auto* bench = app.add_subcommand("bench", "print the benchmark figures of README.md");
  addModelOptions(bench, model_options);
  double bench_duration = 10.0;
  bench->add_option("--duration", bench_duration, "simulated seconds of standing")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "duet: " << e.what() << "\n";
    return 2;
  }
  try {
    if (*model) return runModel(model_options, as_json);
    if (*stand) return runStand(model_options, duration);
    if (*bench) return runBench(model_options, bench_duration);
  } catch (const duet::InputError& e) {
    std::cerr << "duet: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
