// duet render: runs a trial, records every frame's decorations while it runs (TrialParams::on_frame)
// and afterwards draws the recorded frames offscreen into DIR/video.mp4 (and optional PNGs).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "progress.h"
#include "command.h"
#include "trial_options.h"
#include "duet/experiments/config.h"
#include "duet/experiments/interrupt.h"
#include "duet/experiments/trial.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/render/capture.h"
#include "duet/render/renderer.h"
#include "duet/render/video.h"
#include "duet/robot/leading.h"
#include "duet/robot/robot.h"

namespace duet::cli {

namespace {

namespace fs = std::filesystem;
using render::Vec3f;

struct RenderCliOptions {
  std::string urdf = robot::defaultRobotUrdf();
  std::string mass_model = "paper";
  std::string signals;
  std::shared_ptr<TrialKeyOptions> keys = std::make_shared<TrialKeyOptions>();  ///< --partner, --duration, --seed
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool force = false;
  int width = 1280, height = 720;
  double fps = 30;
  std::string camera = "side";
  int png_every = 0;
  std::string audio = "on";
  int supersample = 2;
};

/// Single-quoted for /bin/sh.
std::string quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string ffmpegCommandQuoted() { return quote(render::ffmpegCommand()); }

Vec3f toVec3f(const SimTK::Vec3& v) { return {float(v[0]), float(v[1]), float(v[2])}; }

/// What the overlay and the arrows need beyond the decorations, per recorded frame.
struct FrameExtras {
  SimTK::Vec3 palm[2];        ///< palm origins, Ground
  SimTK::Rotation R_GB;       ///< base orientation
  SimTK::Vec3 wrist_force[2]; ///< wrist F/T external force (what acts on the hand), Ground
};

/// A cue window: [t0, t1) with the HW force (base frame) on hand `side`.
struct CueWindow {
  double t0 = 0, t1 = 0;
  int side = 0;
  int step = 0, box_step = 0;
  SimTK::Vec3 f_B{0};
  std::string what;  ///< e.g. "HW+HD left hand"
};

struct SpeechWindow {
  double t0 = 0, t1 = 0;
  std::string text;
};

/// The trial's cue windows as the trial ran them: the cues of the schedule it ran whose "cue"
/// event happened, cut at a safety stop.
std::vector<CueWindow> findCueWindows(const robot::SignalSet& signals, const experiments::TrialResult& r) {
  std::vector<CueWindow> windows;
  if (!signals.hasUpperBodyCue() || !r.schedule) return windows;
  const auto& cues = r.schedule->cues;
  const double stop = r.safety_stop_time_s ? *r.safety_stop_time_s : SimTK::Infinity;
  std::string names;
  for (auto [flag, name] : {std::pair{robot::SignalSet::HW, "HW"}, {robot::SignalSet::HD, "HD"}, {robot::SignalSet::TR, "TR"}})
    if (signals.has(flag)) names += (names.empty() ? "" : "+") + std::string(name);
  for (const auto& e : r.events) {
    if (e.kind != experiments::EventKind::Cue) continue;
    if (e.step < 1 || e.step > int(cues.size())) continue;
    const robot::StepCue& c = cues[std::size_t(e.step - 1)];
    CueWindow w;
    w.t0 = e.t;
    w.t1 = std::min(c.cue_end_s, stop);
    w.side = c.foot == robot::Foot::Left ? 0 : 1;
    w.step = e.step;
    w.box_step = c.box_step;
    w.f_B = SimTK::Vec3(c.F_app[0], c.F_app[1], c.F_app[2]);
    w.what = names + (w.side == 0 ? " left hand" : " right hand");
    windows.push_back(w);
  }
  return windows;
}

std::vector<SpeechWindow> findSpeech(const experiments::TrialParams& p, const experiments::TrialResult& r) {
  std::vector<SpeechWindow> out;
  if (!p.leading) return out;
  for (const auto& e : r.events)
    if (e.kind == experiments::EventKind::Speech)
      out.push_back({e.t, e.t + robot::calcSpeechDuration(e.text, p.leading->speech), e.text});
  return out;
}

/// The planned footholds of the plan the trial ran (the box step's corners and the start), one
/// rectangle each: the sole contact box, centred (zmp_forward_m, zmp_outward_m) from the sole
/// frame (robot::GaitParams).
std::vector<render::Footprint> findFootprints(const experiments::TrialParams& p, const robot::FootstepPlan& plan) {
  const auto& g = p.walking.gait;
  std::vector<std::pair<robot::Foot, robot::FootPose>> poses = {
      {robot::Foot::Left, plan.footAt(robot::Foot::Left, 0)}, {robot::Foot::Right, plan.footAt(robot::Foot::Right, 0)}};
  for (const auto& s : plan.steps()) poses.emplace_back(s.foot, s.to);
  std::vector<render::Footprint> out;
  for (const auto& [foot, pose] : poses) {
    const double out_sign = foot == robot::Foot::Left ? 1 : -1;
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    const double dx = g.zmp_forward_m, dy = out_sign * g.zmp_outward_m;
    render::Footprint f;
    f.x = float(pose.p.x() + c * dx - s * dy);
    f.y = float(pose.p.y() + s * dx + c * dy);
    f.yaw = float(pose.yaw);
    f.rgba = foot == robot::Foot::Left ? render::Rgba{0.45f, 0.58f, 0.82f, 1} : render::Rgba{0.86f, 0.58f, 0.42f, 1};
    const bool seen = std::any_of(out.begin(), out.end(), [&](const render::Footprint& o) {
      return std::hypot(o.x - f.x, o.y - f.y) < 1e-3f;  // the loop revisits every corner
    });
    if (!seen) out.push_back(f);
  }
  return out;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// The overlay text and arrows of every frame, from the trial's events and the extras.
void annotate(render::Recording& rec, const std::vector<FrameExtras>& extras,
              const experiments::TrialParams& p, const experiments::TrialResult& r) {
  const auto cues = findCueWindows(p.leading ? p.leading->signals : robot::SignalSet{}, r);
  const auto speech = findSpeech(p, r);
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    render::Frame& f = rec.frames[i];
    const FrameExtras& x = extras[i];
    const double t = f.t;
    int step = 0;  // the step in progress, or the last one
    for (const auto& e : r.events) {
      if (e.t > t) break;
      if (e.kind == experiments::EventKind::Liftoff) step = std::max(step, e.step);
    }
    f.overlay.push_back("t = " + fixed(t, 2) + " s");
    f.overlay.push_back("signals: " + r.signals);
    f.overlay.push_back("step: " + (step > 0 ? std::to_string(step) + " (box step " +
                                                   std::to_string((step - 1) % 6 + 1) + ")"
                                             : std::string("standing")));
    for (const auto& c : cues)
      if (t >= c.t0 && t < c.t1) {
        f.overlay.push_back("cue: " + c.what);
        if (c.f_B.norm() > 0) {  // the HW force the robot applies to its partner, at the palm
          render::ForceArrow a;
          a.point = toVec3f(x.palm[c.side]);
          a.force = toVec3f(x.R_GB * c.f_B);
          a.rgba = {0.95f, 0.55f, 0.05f, 1};
          f.forces.push_back(a);
        }
      }
    for (int side = 0; side < 2; ++side) {  // measured contact forces (zero without a partner)
      render::ForceArrow a;
      a.point = toVec3f(x.palm[side]);
      a.force = toVec3f(x.wrist_force[side]);
      a.rgba = {0.85f, 0.1f, 0.1f, 1};
      f.forces.push_back(a);
    }
    if (r.safety_stop && t >= *r.safety_stop_time_s) f.overlay.push_back("SAFETY STOP");
    if (r.fell && t >= *r.fall_time_s) f.overlay.push_back("FALL");
    for (const auto& s : speech)
      if (t >= s.t0 && t < s.t1) f.caption = "\"" + s.text + "\"";
  }
}

/// The robot's speech (SC, SD) as one WAV track: each sentence by espeak-ng at its cue time,
/// mixed by ffmpeg. Returns "" when there is nothing to say.
std::string makeSpeechTrack(const std::vector<SpeechWindow>& speech, double words_per_minute,
                            double duration_s, const fs::path& dir) {
  if (speech.empty()) return "";
  std::vector<std::string> parts;
  std::ostringstream mix;
  mix << ffmpegCommandQuoted() << " -hide_banner -loglevel error -nostdin -y";
  for (std::size_t i = 0; i < speech.size(); ++i) {
    const std::string wav = (dir / (".speech_" + std::to_string(i) + ".wav")).string();
    const std::string cmd = "espeak-ng -s " + std::to_string(int(std::lround(words_per_minute))) +
                            " -w " + quote(wav) + " " + quote(speech[i].text);
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("espeak-ng failed: " + cmd);
    parts.push_back(wav);
    mix << " -i " << quote(wav);
  }
  // Each sentence delayed to its start (ms), all mixed and padded to the video's length.
  mix << " -filter_complex \"";
  for (std::size_t i = 0; i < speech.size(); ++i) {
    const long ms = std::lround(1000 * speech[i].t0);
    mix << "[" << i << ":a]adelay=" << ms << ":all=1[a" << i << "];";
  }
  for (std::size_t i = 0; i < speech.size(); ++i) mix << "[a" << i << "]";
  mix << "amix=inputs=" << speech.size() << ":normalize=0:duration=longest,apad,atrim=0:"
      << fixed(duration_s, 3) << "[out]\" -map \"[out]\" -ar 22050 -ac 1 ";
  const std::string track = (dir / ".speech.wav").string();
  mix << quote(track);
  const int status = std::system(mix.str().c_str());
  for (const auto& w : parts) std::remove(w.c_str());
  if (status != 0) throw std::runtime_error("ffmpeg failed to mix the speech track");
  return track;
}

struct RenderStats {
  std::size_t frames = 0;
  double video_s = 0, trial_wall_s = 0, render_wall_s = 0;
};

/// The video's parameters from the options. @throws InputError naming the option.
render::VideoParams checkVideoOptions(const RenderCliOptions& o) {
  experiments::requireOutputFolder(o.out, o.force);
  render::VideoParams video;
  video.width = o.width;
  video.height = o.height;
  video.fps = o.fps;
  render::VideoWriter::validate(video);
  if (o.png_every < 0) throw InputError("--png-every: " + std::to_string(o.png_every) + " must be >= 0");
  if (o.audio != "on" && o.audio != "off") throw InputError("--audio: '" + o.audio + "' is not on or off");
  if (o.supersample < 1 || o.supersample > 2)
    throw InputError("--supersample: " + std::to_string(o.supersample) + " is not 1 or 2");
  return video;
}

/// The trial's parameters, built and checked as duet trial builds them.
experiments::TrialParams buildRenderTrial(const RenderCliOptions& o) {
  return experiments::buildTrialParams(o.signals, o.config, o.sets, trialKeyOverrides(*o.keys));
}

/// ffmpeg (and espeak-ng for a speech track) must be there before the trial runs.
void requireTools(bool want_audio) {
  if (std::system((ffmpegCommandQuoted() + " -version >/dev/null 2>&1").c_str()) != 0)
    throw std::runtime_error("ffmpeg not found (install Debian's ffmpeg, or set DUET_FFMPEG)");
  if (want_audio && std::system("espeak-ng --version >/dev/null 2>&1") != 0)
    throw std::runtime_error("espeak-ng not found (install Debian's espeak-ng, or use --audio off)");
}

/// What a rendered trial recorded: every frame's scene and the extras its overlay needs.
struct RecordedTrial {
  render::Recording rec;
  std::vector<FrameExtras> extras;
  experiments::TrialResult result;
  double wall_s = 0;
};

/// Runs the trial into its folder `o.out`, capturing each frame (no drawing while it runs).
void recordTrial(const std::shared_ptr<const robot::RobotModel>& model, experiments::TrialParams p,
                 const RenderCliOptions& o, bool quiet, RecordedTrial& out) {
  render::SceneCapture capture(out.rec);
  p.frame_rate_hz = o.fps;
  p.on_frame = [&](const coupling::CoSimulation& sim) {
    // A copy at Dynamics for the wrist F/T; the simulation's own state is not touched (the
    // contact's "next anchor" caches are recomputed by the next step before it commits them).
    SimTK::State s = sim.getState();
    sim.system().realize(s, SimTK::Stage::Dynamics);
    out.rec.frames.push_back(capture.capture(sim.system(), s));
    const robot::RobotSensors sensors = sim.robot().readSensors(s, sim.getBodyAccelerations());
    FrameExtras x;
    x.R_GB = sim.robot().findLinkTransformInGround(s, robot::ReemcNames::base).R();
    for (int side = 0; side < 2; ++side) {
      x.palm[side] = sim.robot().findLinkTransformInGround(s, robot::ReemcNames::hand[side]).p();
      const SimTK::Rotation R_GS = sim.robot().findLinkTransformInGround(s, robot::ReemcNames::wrist_ft[side]).R();
      x.wrist_force[side] = R_GS * sensors.wrist[side].external_S[1];
    }
    out.extras.push_back(x);
  };
  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress("trial", !quiet);
  out.result = experiments::runTrialFolder(model, p, o.out, {}, [&](double f) { progress.update(f); }).result;
  progress.finish();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Draws and encodes the recorded frames into DIR/video.mp4 (and the optional PNGs).
/// Returns the wall time, s.
double encodeVideo(render::Renderer& renderer, const render::Recording& rec, const render::VideoParams& video,
                   const RenderCliOptions& o, render::CameraView view, bool quiet) {
  const fs::path dir(o.out);
  if (o.png_every > 0) fs::create_directories(dir / "frames");
  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress("render", !quiet);
  render::VideoWriter writer((dir / "video.mp4").string(), video);
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    experiments::throwIfInterrupted();  // SIGINT/SIGTERM: the temporary folder goes (replaceFolder)
    const render::Frame& f = rec.frames[i];
    renderer.draw(rec, f, render::placeCamera(view, rec, f));
    const auto& rgb = renderer.readRgb();
    writer.write(rgb);
    if (o.png_every > 0 && i % std::size_t(o.png_every) == 0) {
      std::ostringstream name;
      name << "frame_" << std::setw(5) << std::setfill('0') << i << ".png";
      render::writePng((dir / "frames" / name.str()).string(), o.width, o.height, rgb);
    }
    if (i % 30 == 0) progress.update(double(i) / double(rec.frames.size()));
  }
  writer.finish();
  progress.finish();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RenderStats renderInto(render::Renderer& renderer, const std::shared_ptr<const robot::RobotModel>& model,
                       const experiments::TrialParams& p, render::VideoParams video, render::CameraView view,
                       const RenderCliOptions& o, bool want_audio, bool quiet);

/// The whole job: validate, run and record the trial, draw and encode. Progress on stderr
/// unless `quiet`; the summary line on stdout unless `quiet`.
RenderStats renderTrial(const RenderCliOptions& o, bool quiet) {
  // Everything the user gave is checked before the trial runs.
  render::VideoParams video = checkVideoOptions(o);
  const render::CameraView view = render::parseCameraView(o.camera);
  const experiments::TrialParams p = buildRenderTrial(o);
  const auto model = robot::RobotModel::load(o.urdf, robot::parseMassModel(o.mass_model));
  const bool want_audio = o.audio == "on" && p.leading->signals.hasSpeech();
  requireTools(want_audio);
  // Renderer first: a GL or font problem shows before the trial is simulated.
  render::RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.supersample = o.supersample;
  render::Renderer renderer(ro);
  RenderStats stats;
  experiments::replaceFolder(o.out, o.force, [&](const std::string& tmp) {
    RenderCliOptions in_tmp = o;
    in_tmp.out = tmp;
    stats = renderInto(renderer, model, p, video, view, in_tmp, want_audio, quiet);
  });
  return stats;
}

/// Runs, records, draws and encodes the trial into the folder o.out (the temporary one).
RenderStats renderInto(render::Renderer& renderer, const std::shared_ptr<const robot::RobotModel>& model,
                       const experiments::TrialParams& p, render::VideoParams video, render::CameraView view,
                       const RenderCliOptions& o, bool want_audio, bool quiet) {
  RecordedTrial trial;
  recordTrial(model, p, o, quiet, trial);
  const experiments::TrialResult& r = trial.result;
  trial.rec.footprints = findFootprints(p, r.schedule->plan);
  annotate(trial.rec, trial.extras, p, r);

  const double video_s = double(trial.rec.frames.size()) / o.fps;
  if (want_audio)
    video.audio_wav = makeSpeechTrack(findSpeech(p, r), p.leading->speech.words_per_minute, video_s, fs::path(o.out));
  const double render_wall = encodeVideo(renderer, trial.rec, video, o, view, quiet);
  if (!video.audio_wav.empty()) std::remove(video.audio_wav.c_str());
  const std::size_t frames = trial.rec.frames.size();
  if (!quiet)
    info() << r.signals << ": " << frames << " frames (" << fixed(video_s, 3) << " s) at " << o.width << "x"
              << o.height << ", " << o.fps << " fps, camera " << render::toString(view) << "; trial "
              << fixed(trial.wall_s, 2) << " s, render " << fixed(render_wall, 2) << " s = "
              << fixed(double(frames) / render_wall, 1) << " frames/s (" << fixed(video_s / render_wall, 2)
              << "x real time); " << renderer.glRenderer() << "\n";
  return {frames, video_s, trial.wall_s, render_wall};
}

int runRender(const RenderCliOptions& o) {
  renderTrial(o, false);
  return 0;
}

}  // namespace

void printRenderBench(std::ostream& out, double duration_s) {
  RenderCliOptions o;
  o.signals = "HW";
  o.keys->partner = "none";
  o.keys->duration = duration_s;
  o.audio = "off";
  const fs::path dir = fs::temp_directory_path() / ("duet_render_bench_" + std::to_string(::getpid()));
  o.out = dir.string();
  o.force = true;  // a fresh temporary folder of its own
  RenderStats st;
  try {
    st = renderTrial(o, true);
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  fs::remove_all(dir);
  out << "render " << o.width << "x" << o.height << " at " << o.fps << " fps (2x2 supersampled, H.264), "
      << duration_s << " s trial, robot alone\n"
      << "  frames per second                        " << fixed(double(st.frames) / st.render_wall_s, 1) << "\n"
      << "  real-time factor (drawing + encoding)    " << fixed(st.video_s / st.render_wall_s, 2) << "x\n";
}

void addRenderCommand(CLI::App& app, CommandList& list) {
  auto o = std::make_shared<RenderCliOptions>();
  auto* cmd = app.add_subcommand("render", "a trial as a video (offscreen, no display needed)");
  cmd->add_option("--urdf", o->urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o->mass_model, "paper or urdf")->capture_default_str();
  cmd->add_option("--signals", o->signals, "NS, or HW, HD, TR, SC, SD joined by +")->required();
  addTrialKeyOptions(cmd, o->keys);
  cmd->add_option("--config", o->config, "YAML file of configuration keys");
  cmd->add_option("--set", o->sets, "KEY=VALUE (repeatable)");
  cmd->add_option("--out", o->out, "output directory (video.mp4 and the trial's files; absent or empty, or --force)")
      ->required();
  cmd->add_flag("--force", o->force, "replace a non-empty --out folder (no file of the earlier run stays)");
  cmd->add_option("--width", o->width, "pixels, even, 2..7680")->capture_default_str();
  cmd->add_option("--height", o->height, "pixels, even, 2..7680")->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per second of simulated time")->capture_default_str();
  cmd->add_option("--camera", o->camera, "side, front, top or follow")->capture_default_str();
  cmd->add_option("--png-every", o->png_every, "also write every Nth frame as DIR/frames/frame_NNNNN.png (0: none)")
      ->capture_default_str();
  cmd->add_option("--audio", o->audio, "on: the robot's speech (SC, SD) as the audio track (espeak-ng)")
      ->capture_default_str();
  cmd->add_option("--supersample", o->supersample, "anti-aliasing: 2 draws at twice the size and filters down, 1 is off")
      ->capture_default_str();
  list.push_back({cmd, [o] { return runRender(*o); }});
}

}  // namespace duet::cli
