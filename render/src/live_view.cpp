// The live view: Simbody's Visualizer, its mode from the speed, its camera from the renderer's
// side view, and a window the user may close while the simulation goes on.
#include "duet/render/live_view.h"

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "duet/render/renderer.h"

namespace duet::render {

namespace {

/// The visualizer program's name: SIMBODY_VISUALIZER_NAME, which Simbody reads, or the
/// release build's name. Debian's Simbody is built without NDEBUG and so would look for the
/// debug build's simbody-visualizer_d, which Debian does not ship: the variable is set here.
std::string visualizerName() {
  if (const char* name = std::getenv("SIMBODY_VISUALIZER_NAME"); name != nullptr && *name != '\0')
    return name;
  setenv("SIMBODY_VISUALIZER_NAME", "simbody-visualizer", 1);
  return "simbody-visualizer";
}

/// The child of this process running `program` (Simbody forked it and does not say its id),
/// or -1. /proc/PID/stat: "PID (COMM) STATE PPID ...", COMM the program's file name cut to 15
/// characters (read there, not from /proc/PID/exe, which a child that has ended has no more).
pid_t findChild(const std::string& program) {
  namespace fs = std::filesystem;
  const std::string comm = fs::path(program).filename().string().substr(0, 15);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const std::size_t open = line.find('('), close = line.rfind(')');  // COMM may hold spaces
    if (open == std::string::npos || close == std::string::npos || close < open) continue;
    char state = 0;
    long ppid = -1;
    if (std::sscanf(line.c_str() + close + 1, " %c %ld", &state, &ppid) != 2 || ppid != getpid()) continue;
    if (line.compare(open + 1, close - open - 1, comm) == 0) return pid_t(std::stol(name));
  }
  return -1;
}

SimTK::Vec3 toVec3(const Vec3f& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

/// duet render's side view of a one-frame recording at `state` (the videos' camera), as the
/// Visualizer's camera: its frame has -z looking at the target and y up on the screen.
void placeSideCamera(SimTK::Visualizer& viz, const SimTK::MultibodySystem& system, const SimTK::State& state) {
  Frame frame;
  const SimTK::Vec3 com = system.getMatterSubsystem().calcSystemMassCenterLocationInGround(state);
  frame.focus = {float(com[0]), float(com[1]), float(com[2])};
  const Camera c = placeCamera(CameraView::Side, Recording{}, frame);
  const SimTK::Vec3 eye = toVec3(c.eye), target = toVec3(c.target), up = toVec3(c.up);
  const SimTK::Rotation R_GC(SimTK::UnitVec3(eye - target), SimTK::ZAxis, up, SimTK::YAxis);
  viz.setCameraTransform(SimTK::Transform(R_GC, eye));
  viz.setCameraFieldOfView(c.fov_y_deg * SimTK::Pi / 180);
  viz.setCameraClippingPlanes(0.05, 50);  // m: a hand near the eye to the far floor
}

}  // namespace

std::optional<std::string> LiveView::displayProblem() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    return std::string("no X display (DISPLAY is not set): log in with ssh -X, or run under xvfb-run");
  return std::nullopt;
}

LiveView::LiveView(const LiveViewOptions& o) : options_(o) {
  if (!(o.speed >= 0) || !(o.speed < SimTK::Infinity))
    throw std::invalid_argument("live view speed must be >= 0 and finite");
  if (!(o.frame_rate_hz > 0) || !(o.frame_rate_hz < SimTK::Infinity))
    throw std::invalid_argument("live view frame rate must be > 0 and finite");
  // A window closed by the user: the next write to its pipe fails with EPIPE (Simbody throws,
  // show() stops drawing) rather than the default SIGPIPE ending the process.
  std::signal(SIGPIPE, SIG_IGN);
}

LiveView::~LiveView() { close(); }

void LiveView::start(const SimTK::MultibodySystem& system, const SimTK::State& state) {
  // Simbody forks before it looks for the program, and a child that finds none returns into
  // the caller as a second process: it must be there before Simbody is asked.
  const std::string dir = DUET_SIMBODY_VIZ_DIR "/", program = dir + visualizerName();
  if (access(program.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot start the live view: " + program +
                             " not found (Debian's libsimbody3.7 installs it)");
  try {
    viz_ = std::make_unique<SimTK::Visualizer>(system, SimTK::Array_<SimTK::String>{dir});
  } catch (const std::exception& e) {
    // The program started but ended before the handshake: it found no display it can use
    // (freeglut has said why on stderr). Reap it.
    if (const pid_t child = findChild(program); child > 0) waitpid(child, nullptr, 0);
    const char* display = std::getenv("DISPLAY");
    const std::string why = std::string(e.what()) == "std::exception" ? "it ended before answering" : e.what();
    throw DisplayUnavailable("simbody-visualizer cannot open a window on DISPLAY=" +
                             std::string(display ? display : "") + " (" + why +
                             "; an X server with GLX must answer there)");
  }
  system_ = &system;
  child_ = findChild(program);
  SimTK::Visualizer& v = *viz_;
  v.setShutdownWhenDestructed(true);
  v.setWindowTitle(options_.title);
  v.setSystemUpDirection(SimTK::ZAxis);
  v.setGroundHeight(0);
  v.setBackgroundType(SimTK::Visualizer::GroundAndSky);
  v.setShowSimTime(true);
  v.setShowFrameRate(false);
  v.setDesiredFrameRate(options_.frame_rate_hz);
  if (options_.speed > 0) {
    v.setMode(SimTK::Visualizer::RealTime);
    v.setRealTimeScale(options_.speed);
    // Unbuffered: each frame is sent from the simulation's thread, so a closed window is
    // noticed there (and no State copies are queued for a drawing thread).
    v.setDesiredBufferLengthInSec(0);
  } else {
    v.setMode(SimTK::Visualizer::Sampling);
  }
  placeSideCamera(v, system, state);
}

void LiveView::show(const SimTK::MultibodySystem& system, const SimTK::State& state) {
  if (closed_ || lost_) return;
  if (system_ != nullptr && system_ != &system) throw std::logic_error("LiveView::show: another system");
  const bool realized = state.getSystemStage() >= SimTK::Stage::Position;
  SimTK::State copy;
  if (!realized) {
    copy = state;
    system.realize(copy, SimTK::Stage::Position);
  }
  const SimTK::State& s = realized ? state : copy;
  if (!viz_) start(system, s);
  try {
    viz_->report(s);
    ++frames_;
  } catch (const std::exception&) {
    // The window was closed (its pipe is gone): the simulation goes on without the view.
    lost_ = true;
    viz_->setShutdownWhenDestructed(false);
    viz_.reset();
  }
}

void LiveView::close() {
  closed_ = true;
  if (viz_) {
    try {
      viz_->shutdown();
    } catch (const std::exception&) {
      // Already gone: nothing left to shut down.
    }
    viz_->setShutdownWhenDestructed(false);
    viz_.reset();
  }
  // Simbody 3.7's shutdown() tells the window to stop listening before it sends Shutdown, so
  // the window never reads it and stays (until a key is pressed in it): end it here, and reap
  // it (the id stays ours until waitpid, so no other process can be hit).
  if (child_ > 0) {
    kill(child_, SIGTERM);
    waitpid(child_, nullptr, 0);
    child_ = -1;
  }
}

}  // namespace duet::render
