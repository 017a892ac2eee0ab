#pragma once
// A live view of a running simulation in Simbody's own Visualizer: the simbody-visualizer
// program (Debian's libsimbody3.7) in a window on the X display named by DISPLAY. The view only
// reads the states it is shown: a simulation runs the same with it or without it.

#include <Simbody.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace duet::render {

/// No window can be opened on the display DISPLAY names (no X server answers, or no GLX).
class DisplayUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LiveViewOptions {
  /// Simulated seconds shown per real second (the Visualizer's RealTime mode: a simulation
  /// faster than that waits for the clock, a slower one is shown at its own pace). 0: the
  /// simulation is never slowed, and frames arriving faster than frame_rate_hz are dropped
  /// (Sampling mode).
  double speed = 1.0;
  double frame_rate_hz = 30;  ///< Hz of real time, at most; the rate frames are shown at
  std::string title = "duet";
};

/// A Simbody Visualizer on a system, opened on the first frame (a simulation builds its system
/// when it starts), its camera placed there as duet render's side view (camera.cpp: the mass
/// centre from 3.6 m on -y), the floor at z = 0, the simulated time shown. Closing the window
/// ends the view, not the simulation.
class LiveView {
 public:
  /// Why no view can open here ("DISPLAY is not set"), or nothing when DISPLAY names a
  /// display (whether an X server answers there, show() finds out).
  static std::optional<std::string> displayProblem();

  /// Checks the options; opens nothing yet. Ignores SIGPIPE for the process, so that a window
  /// closed by the user makes the next write fail (show() then stops drawing) instead of ending
  /// the process. @throws std::invalid_argument for a speed < 0 or a frame rate <= 0.
  explicit LiveView(const LiveViewOptions& options = {});
  /// Shuts the window down (close()).
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// Draws `state` of `system` (the same system at every call, outliving the view; the state
  /// realized to Position at least, or a copy is realized; neither is modified). The first call
  /// starts simbody-visualizer and places the camera. After the window was closed, does nothing.
  /// @throws DisplayUnavailable when the visualizer starts but cannot open its window,
  /// std::runtime_error when it is not installed (first call), std::logic_error for another
  /// system than the first call's.
  void show(const SimTK::MultibodySystem& system, const SimTK::State& state);
  /// Closes the window and ends the visualizer process (waits for it to end); further show()
  /// calls do nothing.
  void close();
  /// Frames shown so far.
  long framesShown() const { return frames_; }
  /// Whether the window went away (closed by the user) before close().
  bool lost() const { return lost_; }

 private:
  void start(const SimTK::MultibodySystem& system, const SimTK::State& state);

  LiveViewOptions options_;
  const SimTK::MultibodySystem* system_ = nullptr;
  std::unique_ptr<SimTK::Visualizer> viz_;
  int child_ = -1;  ///< the simbody-visualizer process (pid_t), or -1
  long frames_ = 0;
  bool lost_ = false, closed_ = false;
};

}  // namespace duet::render
