// duet walk: the robot alone loops the box step (or a footstep file), with optional external
// forces and upper-body sweeps; writes a trial folder.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "model_options.h"
#include "progress.h"
#include "trial_options.h"
#include "duet/experiments/config.h"
#include "duet/experiments/trial.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/robot/robot.h"

namespace duet::cli {

namespace {

struct WalkOptions {
  double duration = 30.0;
  std::string out;
  bool force = false;
  std::string stabilizer = "on";
  std::string footsteps;
  // Defaults come from the parameter structs (one place for each).
  double step_time = robot::GaitParams{}.step_s;
  double double_support = robot::GaitParams{}.double_support_s;
  double pelvis_height = robot::WalkingParams{}.pelvis_height_m;
  std::vector<double> hand_force;  ///< fx fy fz on each hand, N, world
  std::vector<double> push;        ///< fx fy fz t duration on the pelvis
  double torso_yaw_amplitude = 0, elbow_amplitude = 0;
};

int runWalkCommand(const ModelOptions& o, const WalkOptions& w) {
  experiments::requireOutputFolder(w.out, w.force);
  requirePositiveDuration(w.duration);
  experiments::TrialParams p;
  p.duration_s = w.duration;
  p.walking.gait.step_s = w.step_time;
  p.walking.gait.double_support_s = w.double_support;
  p.walking.pelvis_height_m = w.pelvis_height;
  if (w.stabilizer != "on" && w.stabilizer != "off")
    throw InputError("--stabilizer: '" + w.stabilizer + "' is not on or off");
  p.walking.stabilizer.enabled = w.stabilizer == "on";
  if (!w.footsteps.empty()) p.footsteps = experiments::readFootstepFile(w.footsteps);
  if (!w.hand_force.empty()) {
    if (w.hand_force.size() != 3) throw InputError("--hand-force: expected FX,FY,FZ");
    for (const char* hand : robot::ReemcNames::hand)
      p.forces.push_back({hand, SimTK::Vec3(0.13, 0.02, 0),
                          SimTK::Vec3(w.hand_force[0], w.hand_force[1], w.hand_force[2])});
  }
  if (!w.push.empty()) {
    if (w.push.size() != 5 || !(w.push[4] > 0))
      throw InputError("--push: expected FX,FY,FZ,T,DURATION with DURATION > 0");
    p.forces.push_back({robot::ReemcNames::base, SimTK::Vec3(0),
                        SimTK::Vec3(w.push[0], w.push[1], w.push[2]), w.push[3], w.push[3] + w.push[4]});
  }
  p.torso_yaw_amplitude_rad = w.torso_yaw_amplitude;
  p.elbow_amplitude_rad = w.elbow_amplitude;
  const auto model = loadModel(o);
  ProgressLine progress("walking");
  experiments::TrialRecord record;
  experiments::replaceFolder(w.out, w.force, [&](const std::string& tmp) {
    record = experiments::runTrialFolder(model, p, tmp, {}, [&](double f) { progress.update(f); });
  });
  progress.finish();
  const experiments::TrialResult& r = record.result;
  info() << "steps " << r.robot_steps << (r.fell ? ", FELL at " + std::to_string(*r.fall_time_s) + " s" : "")
            << ", max landing error " << r.max_landing_error_m * 1e3 << " mm / "
            << r.max_landing_yaw_error_rad * 180 / SimTK::Pi << " deg, ZMP in support "
            << 100 * r.zmp_in_support_fraction << "%, max trunk tilt "
            << r.max_trunk_tilt_rad * 180 / SimTK::Pi << " deg, max stance slide "
            << r.max_stance_slide_m * 1e3 << " mm, " << r.real_time_factor << "x real time\n";
  return 0;
}

}  // namespace

void addWalkCommand(CLI::App& app, CommandList& list, ModelOptions& model_options) {
  auto* cmd = app.add_subcommand("walk", "the robot alone loops the box step");
  addModelOptions(cmd, model_options);
  auto o = std::make_shared<WalkOptions>();
  cmd->add_option("--duration", o->duration, "stepping time, s (one step per step time)")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory (absent or empty, or --force)")->required();
  cmd->add_flag("--force", o->force, "replace a non-empty --out folder (no file of the earlier run stays)");
  cmd->add_option("--stabilizer", o->stabilizer, "on or off")->capture_default_str();
  cmd->add_option("--footsteps", o->footsteps,
                  "YAML list of steps {foot: left|right, dx, dy, dyaw} instead of the box step");
  cmd->add_option("--step-time", o->step_time, "s per step")->capture_default_str();
  cmd->add_option("--double-support", o->double_support, "s of each step in double support")->capture_default_str();
  cmd->add_option("--pelvis-height", o->pelvis_height, "pelvis height while walking, m")->capture_default_str();
  cmd->add_option("--hand-force", o->hand_force, "constant force on each hand, N (world): FX,FY,FZ")->delimiter(',');
  cmd->add_option("--push", o->push, "push on the pelvis: FX,FY,FZ,T,DURATION (N, s)")->delimiter(',');
  cmd->add_option("--torso-yaw-amplitude", o->torso_yaw_amplitude, "torso yaw oscillation at the step rate, rad");
  cmd->add_option("--elbow-amplitude", o->elbow_amplitude, "elbow oscillation at the step rate, rad");
  list.push_back({cmd, [&model_options, o] { return runWalkCommand(model_options, *o); }});
}

}  // namespace duet::cli
