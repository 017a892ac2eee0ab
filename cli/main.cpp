// duet: the command line. Exit codes: 0 success, 1 runtime failure (a full disk too), 2 bad input,
// 130 / 143 interrupted by SIGINT / SIGTERM (docs/reliability.md).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "command.h"
#include "model_options.h"
#include "progress.h"
#include "trial_options.h"
#include "duet/experiments/bench.h"
#include "duet/mujoco_twin/twin.h"
#include "duet/experiments/config.h"
#include "duet/experiments/interrupt.h"
#include "duet/experiments/metrics.h"
#include "duet/experiments/provenance.h"
#include "duet/experiments/standing.h"
#include "duet/experiments/trial.h"
#include "duet/experiments/trial_folder.h"
#include "duet/human/body.h"
#include "duet/render/live_view.h"
#include "duet/constants.h"
#include "duet/input_error.h"
#include "duet/io.h"
#include "duet/robot/robot.h"

namespace {

using nlohmann::json;
using duet::cli::ModelOptions;
using duet::cli::addModelOptions;
using duet::cli::loadModel;

json vec(const SimTK::Vec3& v) { return json::array({v[0], v[1], v[2]}); }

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
  duet::cli::requirePositiveDuration(duration);
  duet::experiments::StandingParams p;
  p.duration_s = duration;
  duet::cli::ProgressLine progress("standing");
  const auto r = duet::experiments::runStanding(loadModel(o), p, [&](double f) { progress.update(f); });
  progress.finish();
  std::cout << standingJson(r).dump(2) << "\n";
  return 0;
}

double relativeChange(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-12); }

int runBench(const ModelOptions& o, double duration, double walk_duration, double trial_duration,
             double render_duration) {
  const auto model = loadModel(o);
  // Side by side in this process, on this core: the coupled standing hold in duet and in its
  // MuJoCo twin (built from the placed state, mujoco_twin/twin.h), and MuJoCo's own humanoid as
  // the machine's calibration; every real-time factor below is also given as its ratio to it.
  auto hold_sim = duet::experiments::makeCoupledHold(model);
  const auto twin = duet::mujoco_twin::runTwinHold(*hold_sim, duration);
  const auto hold = duet::experiments::runHold(*hold_sim, duration);
  double humanoid_rtf = std::nan("");
  std::cout << "CPU " << duet::mujoco_twin::cpuModel() << ", one core\n";
  try {
    const auto h = duet::mujoco_twin::runHumanoid(duration);
    humanoid_rtf = h.cpu_real_time_factor;
    std::cout << "MuJoCo humanoid (" << h.dofs << " dofs, " << h.step_s * 1e3 << " ms step) " << h.simulated_s
              << " s  " << h.real_time_factor << "x real time (CPU time: " << h.cpu_real_time_factor << "x)\n";
  } catch (const std::exception& e) {
    std::cout << "MuJoCo humanoid: " << e.what() << "\n";
  }
  // Ratios on CPU time: one core's work, whatever else the host runs (wall-clock varies with it).
  auto vs = [&](double cpu_rtf) {
    std::ostringstream o;
    o << " (CPU time: " << cpu_rtf << "x, " << cpu_rtf / humanoid_rtf << " x MuJoCo humanoid)";
    return o.str();
  };
  std::cout << "coupled standing hold " << hold.simulated_s << " s, robot + follower (" << twin.dofs
            << " dofs), step " << twin.step_s * 1e3 << " ms\n"
            << "  duet real-time factor                    " << hold.real_time_factor << "x" << vs(hold.cpu_real_time_factor) << "\n"
            << "  MuJoCo twin real-time factor             " << twin.real_time_factor << "x" << vs(twin.cpu_real_time_factor) << "\n"
            << "  duet / MuJoCo twin (CPU time)            " << hold.cpu_real_time_factor / twin.cpu_real_time_factor << "\n";
  // What Simbody alone takes per step of that scene bounds what any change to duet's code can reach.
  const auto floor = duet::experiments::timeSimbodyFloor(*hold_sim);
  auto floorLine = [&](const char* label, double step_s) {
    const double rtf = hold_sim->integrationStep() / step_s;
    std::ostringstream o;
    o << label << step_s * 1e6 << " us CPU, " << rtf << "x real time, " << rtf / humanoid_rtf
      << " x MuJoCo humanoid, " << rtf / twin.cpu_real_time_factor << " x MuJoCo twin\n";
    return o.str();
  };
  std::cout << "Simbody floor for the coupled scene (realize + solve, no controllers), per 2 ms step\n"
            << floorLine("  realize + Simbody's solve               ", floor.simbody_s)
            << floorLine("  realize + duet's tree-by-tree solve     ", floor.duet_s)
            << floorLine("  realize alone (Dynamics stage)          ", floor.realize_s);
  hold_sim.reset();
  const auto b = duet::experiments::runBench(model, duration, walk_duration, trial_duration);
  const auto& s = b.standing;
  const auto& f = b.standing_fine;
  std::cout << "forward dynamics (robot + ground contact)  " << b.forward_dynamics_us << " us\n"
            << "sensor read (encoders, IMU, 4 F/T)         " << b.sensor_read_us << " us\n"
            << "upper-body controller tick (2 hands, 16 j) " << b.upper_body_tick_us << " us\n"
            << "standing " << s.duration_s << " s, control period and step " << b.standing_period_s * 1e3 << " ms\n"
            << "  real-time factor                         " << s.real_time_factor << "x" << vs(b.standing_cpu_rtf) << "\n"
            << "  base drift                               " << s.base_drift_m * 1e3 << " mm\n"
            << "  ankle Fz sum / weight                    " << s.ankle_fz_sum_N / (s.mass_kg * duet::kGravity) << "\n"
            << "same with a 10x smaller step (" << b.standing_period_s * 1e2 << " ms)\n"
            << "  real-time factor                         " << f.real_time_factor << "x" << vs(b.standing_fine_cpu_rtf) << "\n"
            << "  base drift                               " << f.base_drift_m * 1e3 << " mm\n"
            << "  change of ankle Fz sum                   " << 100 * relativeChange(s.ankle_fz_sum_N, f.ankle_fz_sum_N) << " %\n"
            << "  change of base end position              " << (s.base_end_m - f.base_end_m).norm() * 1e3 << " mm\n"
            << "  change of IMU specific force             " << 100 * relativeChange(s.imu_specific_force_m_s2, f.imu_specific_force_m_s2) << " %\n";
  if (walk_duration > 0) {
    const auto& w = b.walk;
    const auto& wf = b.walk_fine;
    std::cout << "box step " << walk_duration << " s, robot alone, control period and step " << b.walk_period_s * 1e3 << " ms\n"
              << "  real-time factor                         " << w.real_time_factor << "x" << vs(b.walk_cpu_rtf) << " ("
              << w.duration_s << " s simulated with the holds)\n"
              << "  steps, max landing error                 " << w.robot_steps << ", "
              << w.max_landing_error_m * 1e3 << " mm / " << w.max_landing_yaw_error_rad * 180 / SimTK::Pi << " deg\n"
              << "  ZMP in support                           " << 100 * w.zmp_in_support_fraction << " %\n"
              << "same with a 10x smaller step (" << b.walk_period_s * 1e2 << " ms)\n"
              << "  real-time factor                         " << wf.real_time_factor << "x" << vs(b.walk_fine_cpu_rtf) << "\n"
              << "  max landing error                        " << wf.max_landing_error_m * 1e3 << " mm / "
              << wf.max_landing_yaw_error_rad * 180 / SimTK::Pi << " deg\n"
              << "  ZMP in support                           " << 100 * wf.zmp_in_support_fraction << " %\n";
  }
  if (trial_duration > 0) {
    const auto& t = b.trial;
    const auto& tf = b.trial_fine;
    auto peak = [](const duet::experiments::TrialResult& r) {
      return std::max(r.hand[0].peak_force_N, r.hand[1].peak_force_N);
    };
    std::cout << "coupled HW trial " << trial_duration << " s with the follower, control period and step " << b.walk_period_s * 1e3 << " ms\n"
              << "  real-time factor                         " << t.real_time_factor << "x" << vs(b.trial_cpu_rtf) << "\n"
              << "  peak wrist force, follower steps, lag    " << peak(t) << " N, " << t.follower.steps << ", "
              << t.follower.mean_lag_s << " s" << (t.follower.fell ? " (follower fell at " + std::to_string(*t.follower.fall_time_s) + " s)" : "") << "\n"
              << "same with a 10x smaller step (" << b.walk_period_s * 1e2 << " ms)\n"
              << "  real-time factor                         " << tf.real_time_factor << "x" << vs(b.trial_fine_cpu_rtf) << "\n"
              << "  peak wrist force, follower steps, lag    " << peak(tf) << " N, " << tf.follower.steps << ", "
              << tf.follower.mean_lag_s << " s" << (tf.follower.fell ? " (follower fell at " + std::to_string(*tf.follower.fall_time_s) + " s)" : "") << "\n"
              << "  change of peak wrist force               " << 100 * relativeChange(peak(t), peak(tf)) << " %\n"
              << "  change of mean follower lag              " << 100 * relativeChange(t.follower.mean_lag_s, tf.follower.mean_lag_s) << " %\n";
  }
  if (render_duration > 0) duet::cli::printRenderBench(std::cout, render_duration);
  return 0;
}

struct HumanOptions {
  double height = 1.70, mass = 65;
  std::string sex = "female";
  bool json = false;
  std::string urdf;
};

int runHuman(const HumanOptions& h) {
  duet::human::HumanParams p{h.height, h.mass, duet::human::parseSex(h.sex)};
  p.validate();
  const auto body = duet::human::HumanBody::build(p);
  if (!h.urdf.empty()) {
    try {
      duet::writeFileAtomically(h.urdf, body.toUrdf());
    } catch (const std::exception&) {
      throw duet::InputError("--urdf: cannot write '" + h.urdf + "'");
    }
  }
  if (h.json)
    std::cout << body.toJson() << "\n";
  else
    std::cout << "human " << p.height_m << " m, " << body.totalMass() << " kg, "
              << body.segments().size() << " segments, " << body.countRevoluteJoints()
              << " revolute joints\n";
  return 0;
}

struct TrialOptions {
  std::string signals;
  std::shared_ptr<duet::cli::TrialKeyOptions> keys = std::make_shared<duet::cli::TrialKeyOptions>();
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool force = false;
  std::shared_ptr<duet::cli::VisualizeOptions> view = std::make_shared<duet::cli::VisualizeOptions>();
};

int runTrialCommand(const ModelOptions& o, const TrialOptions& t) {
  duet::experiments::requireOutputFolder(t.out, t.force);
  duet::experiments::TrialParams p =
      duet::experiments::buildTrialParams(t.signals, t.config, t.sets, duet::cli::trialKeyOverrides(*t.keys));
  duet::cli::checkVisualizeOptions(*t.view);
  if (t.view->on)
    if (const auto problem = duet::render::LiveView::displayProblem()) duet::failInput("--visualize", *problem);
  const auto model = loadModel(o);
  // The live view only reads each frame's state: the trial's outputs are the same without it.
  std::unique_ptr<duet::render::LiveView> view;
  if (t.view->on) {
    duet::render::LiveViewOptions vo;
    vo.speed = t.view->speed;
    vo.title = "duet trial " + t.signals;
    view = std::make_unique<duet::render::LiveView>(vo);
    p.frame_rate_hz = vo.frame_rate_hz;
    p.on_frame = [&view](const duet::coupling::CoSimulation& sim) {
      try {
        view->show(sim.system(), sim.getState());
      } catch (const duet::render::DisplayUnavailable& e) {
        duet::failInput("--visualize", e.what());  // as without DISPLAY: the run's environment
      }
    };
  }
  duet::cli::ProgressLine progress("trial");
  duet::experiments::TrialRecord record;
  duet::experiments::replaceFolder(t.out, t.force, [&](const std::string& tmp) {
    record = duet::experiments::runTrialFolder(model, p, tmp, {}, [&](double f) { progress.update(f); });
  });
  progress.finish();
  if (view) {
    if (view->lost()) duet::cli::info() << "live view: the window was closed; the trial ran on\n";
    view->close();
  }
  const duet::experiments::TrialResult& r = record.result;
  auto& out = duet::cli::info();
  out << r.signals << ": steps " << r.robot_steps
            << (r.fell ? ", FELL" : "") << (r.safety_stop ? ", SAFETY STOP" : "")
            << ", peak hand force " << std::max(r.hand[0].peak_force_N, r.hand[1].peak_force_N)
            << " N, cue lead " << r.cue_lead_time_s << " s";
  if (r.follower.present)
    out << "; follower: " << r.follower.steps << " steps, " << r.follower.wrong_steps << " wrong, "
              << r.follower.missed_steps << " missed, mean lag " << r.follower.mean_lag_s << " s"
              << (r.follower.fell ? ", FELL" : "");
  out << ", " << r.real_time_factor << "x real time\n";
  return 0;
}

// Each built-in subcommand: its options, bound to storage that lives as long as the command list.

void addModelCommand(CLI::App& app, duet::cli::CommandList& list, ModelOptions& model_options) {
  auto* cmd = app.add_subcommand("model", "load and check a robot model, print its summary");
  addModelOptions(cmd, model_options);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *as_json, "print the summary as JSON");
  list.push_back({cmd, [&model_options, as_json] { return runModel(model_options, *as_json); }});
}

void addHumanCommand(CLI::App& app, duet::cli::CommandList& list) {
  auto* cmd = app.add_subcommand("human", "build the follower's body from anthropometry (de Leva 1996)");
  auto o = std::make_shared<HumanOptions>();
  cmd->add_option("--height", o->height, "stature, m")->capture_default_str();
  cmd->add_option("--mass", o->mass, "body mass, kg")->capture_default_str();
  cmd->add_option("--sex", o->sex, "male or female")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the segments as JSON");
  cmd->add_option("--urdf", o->urdf, "also write the body as a URDF file");
  list.push_back({cmd, [o] { return runHuman(*o); }});
}

void addStandCommand(CLI::App& app, duet::cli::CommandList& list, ModelOptions& model_options) {
  auto* cmd = app.add_subcommand("stand", "the robot stands on the ground holding a posture");
  addModelOptions(cmd, model_options);
  auto duration = std::make_shared<double>(10.0);
  cmd->add_option("--duration", *duration, "simulated seconds")->capture_default_str();
  list.push_back({cmd, [&model_options, duration] { return runStand(model_options, *duration); }});
}

void addTrialCommand(CLI::App& app, duet::cli::CommandList& list, ModelOptions& model_options) {
  auto* cmd = app.add_subcommand("trial", "one trial of the study with the given signals");
  addModelOptions(cmd, model_options);
  auto o = std::make_shared<TrialOptions>();
  cmd->add_option("--signals", o->signals, "NS, or HW, HD, TR, SC, SD joined by +")->required();
  duet::cli::addTrialKeyOptions(cmd, o->keys);
  cmd->add_option("--config", o->config, "YAML file of configuration keys");
  cmd->add_option("--set", o->sets, "KEY=VALUE (repeatable), e.g. signal.f_d=2");
  cmd->add_option("--out", o->out, "output directory (absent or empty, or --force)")->required();
  cmd->add_flag("--force", o->force, "replace a non-empty --out folder (no file of the earlier run stays)");
  duet::cli::addVisualizeOptions(cmd, o->view);
  list.push_back({cmd, [&model_options, o] { return runTrialCommand(model_options, *o); }});
}

struct BenchOptions {
  double standing_s = 10.0, walk_s = 30.0, trial_s = 30.0, render_s = 0;
};

void addBenchCommand(CLI::App& app, duet::cli::CommandList& list, ModelOptions& model_options) {
  auto* cmd = app.add_subcommand("bench", "the benchmark: duet and MuJoCo side by side, as ratios (docs/performance.md)");
  addModelOptions(cmd, model_options);
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--duration", o->standing_s, "simulated seconds of standing")->capture_default_str();
  cmd->add_option("--walk", o->walk_s, "seconds of box step (0 skips walking)")->capture_default_str();
  cmd->add_option("--trial", o->trial_s, "seconds of a coupled HW trial with the follower (0 skips it)")
      ->capture_default_str();
  cmd->add_option("--render", o->render_s, "seconds of trial to render at 1280x720, 30 fps (0 skips it)")
      ->capture_default_str();
  list.push_back({cmd, [&model_options, o] {
                    return runBench(model_options, o->standing_s, o->walk_s, o->trial_s, o->render_s);
                  }});
}

/// "duet 0.1.0 (commit abc1234)": the project version and the commit the build was configured
/// from (cli/CMakeLists.txt).
std::string versionText() {
  return std::string("duet ") + DUET_VERSION + " (commit " + DUET_GIT_COMMIT + ")";
}

/// The subcommands' names, comma-separated, in the order they were added.
std::string commandNames(const CLI::App& app) {
  std::string names;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + c->get_name();
  return names;
}

/// The first word of the command line if it is not an option and names no subcommand, else "".
/// (CLI11 would take it as an unexpected positional and only say a subcommand is required.)
std::string unknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return "";
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
    if (c->check_name(first)) return "";
  return first;
}

/// The commands whose standard output is their product (a listing, a model, JSON figures):
/// --quiet keeps it. Every other command's standard output is information, which --quiet drops.
bool printsProduct(const CLI::App& app) {
  for (const char* name : {"config", "model", "human", "stand", "bench"})
    if (app.got_subcommand(name)) return true;
  return false;
}

/// A stream buffer that drops everything: std::cout's under --quiet.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

/// Runs the subcommand given; maps bad input to exit 2 and other failures to 1.
int runGiven(const duet::cli::CommandList& commands) {
  try {
    for (const auto& c : commands)
      if (*c.app) return c.run();
  } catch (const duet::InputError& e) {
    std::cerr << "duet: " << e.what() << "\n";
    return 2;
  } catch (const duet::experiments::Interrupted& e) {  // SIGINT/SIGTERM: what is kept, how to resume
    std::cerr << "duet: " << e.what() << "\n";
    return e.exitCode();
  } catch (const duet::coupling::SimulationDiverged& e) {  // a run that failed, not a bug of duet's
    std::cerr << "duet: " << e.what() << "\n";
    return 1;
  } catch (const duet::RunFailure& e) {  // a full disk (the file and the reason), a failed trial
    std::cerr << "duet: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {  // the same met by std::filesystem
    std::cerr << "duet: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "duet: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"duet: co-simulation of REEM-C leading a human partner through a box step"};
  app.require_subcommand(1);
  app.fallthrough();  // the subcommands inherit it: --quiet after the command name too
  ModelOptions model_options;  // shared by the commands that load the robot
  duet::cli::CommandList commands;  // one entry per subcommand (command.h)
  addModelCommand(app, commands, model_options);
  addHumanCommand(app, commands);
  addStandCommand(app, commands, model_options);
  duet::cli::addWalkCommand(app, commands, model_options);
  addTrialCommand(app, commands, model_options);
  addBenchCommand(app, commands, model_options);
  duet::cli::addSweepCommand(app, commands);
  duet::cli::addProtocolCommand(app, commands);
  duet::cli::addStatusCommand(app, commands);
  duet::cli::addPlotCommand(app, commands);
  duet::cli::addReportCommand(app, commands);
  duet::cli::addRenderCommand(app, commands);
  duet::cli::addConfigCommand(app, commands);
  app.set_version_flag("--version", versionText(), "print the version and the commit it was built from");
  bool quiet = false;
  app.add_flag("--quiet,-q", quiet, "no progress and no information lines (errors still on stderr); "
                                    "before or after the command");
  if (const std::string bad = unknownCommand(app, argc, argv); !bad.empty()) {
    std::cerr << "duet: unknown command '" << bad << "' (commands: " << commandNames(app) << ")\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    // CLI11 says "A subcommand is required" for `duet` alone: say which ones there are.
    if (app.get_subcommands().empty()) {
      std::cerr << "duet: a command is required (commands: " << commandNames(app) << ")\n";
      return 2;
    }
    std::cerr << "duet: " << e.what() << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << "duet: " << e.what() << "\n";
    return 2;
  }
  duet::cli::setQuiet(quiet);
  static NullBuffer null_buffer;  // outlives main: std::cout is flushed at exit
  if (quiet && !printsProduct(app)) std::cout.rdbuf(&null_buffer);
  duet::experiments::setRunProvenance({DUET_VERSION, DUET_GIT_COMMIT, std::vector<std::string>(argv, argv + argc)});
  return runGiven(commands);
}
