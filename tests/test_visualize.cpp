// duet trial --visualize under Xvfb: Simbody's Visualizer window shows both bodies (the robot's
// light grey links in the window's left half, the follower's blue shirt and skin in its right
// half) while the trial runs, the window is gone when duet exits, and the trial folder is the
// one the same trial writes without the view, also when the window is closed during the trial. Without a display, --visualize is exit 2 with one
// line and no folder. Needs Xvfb (Debian's xvfb), ffmpeg's x11grab and simbody-visualizer
// (libsimbody3.7): a missing one fails the test, naming it.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/duet_test_support.h"
#include "support/summary_test_support.h"
#include "support/png_image.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using duet::test::readText;
using duet::test::shellQuote;
using duet::test::TempDir;
using nlohmann::json;

constexpr int kScreenW = 1280, kScreenH = 1024;  // Xvfb's screen, pixels

using duet::test::Image;
using duet::test::readPng;

/// A child process started with posix_spawnp, stdout and stderr to `log`; -1 if it did not start.
/// Other open descriptors are inherited as they are (Xvfb's -displayfd pipe).
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Xvfb on a display number it picks itself (-displayfd: it writes the number once it takes
/// connections), black root window, no window manager; ended and reaped at scope exit.
class Xvfb {
 public:
  explicit Xvfb(const fs::path& log) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = spawn({"Xvfb", "-displayfd", std::to_string(fds[1]), "-screen", "0",
                  std::to_string(kScreenW) + "x" + std::to_string(kScreenH) + "x24", "-nolisten", "tcp", "-br"},
                 log);
    close(fds[1]);
    if (pid_ > 0) {
      // Blocks until Xvfb writes its display number, or gets EOF when it ends without one.
      std::string number;
      char c;
      while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
      if (!number.empty()) display_ = ":" + number;
    }
    close(fds[0]);
  }
  ~Xvfb() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  /// ":N", or empty when Xvfb did not start.
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

/// The root window of `display` as a PNG at `png`, through ffmpeg's x11grab without the pointer;
/// empty on failure.
Image screenshot(const std::string& display, const fs::path& png) {
  const std::string cmd = "ffmpeg -hide_banner -loglevel error -y -f x11grab -draw_mouse 0 -video_size " +
                          std::to_string(kScreenW) + "x" + std::to_string(kScreenH) + " -i " + display +
                          " -frames:v 1 " + shellQuote(png.string()) + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return {};
  return readPng(png);
}

// The Visualizer's colours under its one light and 0.2 ambient (simbody-visualizer's lighting):
// its sky has red = green < blue, its floor is brown (red > green > blue, red below 170), the
// overlays (sim time at the top left, the View menu at the bottom left) lie in the top and bottom
// 8% of the window, which the counts leave out.

/// The robot's links, white (0.9) and dark grey (0.35) in reemc.urdf: unsaturated (channels
/// within 12 of each other) and lit (brightest channel 60..245, above the shoes' black).
bool isRobotGrey(const std::array<std::uint8_t, 3>& p) {
  const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
  return hi >= 60 && hi <= 245 && hi - lo <= 12;
}

/// The follower's shirt (0.20 0.35 0.62: blue above green above red, which the sky's red = green
/// never has) or skin (0.87 0.68 0.55: red at least 170, brighter than any floor tile).
bool isFollower(const std::array<std::uint8_t, 3>& p) {
  const int r = p[0], g = p[1], b = p[2];
  const bool shirt = g - r >= 15 && b - g >= 20;
  const bool skin = r >= 170 && g >= 110 && r - b >= 40 && g - b >= 15;
  return shirt || skin;
}

struct WindowCounts {
  bool window = false;  ///< any pixel other than the black root
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  ///< the window's bounding box (non-black pixels)
  long robot_left = 0, robot_right = 0, follower_left = 0, follower_right = 0;
  long area() const { return long(x1 - x0 + 1) * long(y1 - y0 + 1); }
};

/// Finds the window (the only non-black pixels: Xvfb -br, no window manager) and counts each
/// body's colours in its left and right halves.
WindowCounts countBodies(const Image& im) {
  WindowCounts c;
  c.x0 = im.width;
  c.y0 = im.height;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto p = im.at(x, y);
      if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;
      c.window = true;
      c.x0 = std::min(c.x0, x), c.x1 = std::max(c.x1, x);
      c.y0 = std::min(c.y0, y), c.y1 = std::max(c.y1, y);
    }
  if (!c.window) return c;
  const int mid = (c.x0 + c.x1) / 2, margin = (c.y1 - c.y0) * 8 / 100;
  for (int y = c.y0 + margin; y <= c.y1 - margin; ++y)
    for (int x = c.x0; x <= c.x1; ++x) {
      const auto p = im.at(x, y);
      const bool left = x < mid;
      if (isRobotGrey(p)) ++(left ? c.robot_left : c.robot_right);
      if (isFollower(p)) ++(left ? c.follower_left : c.follower_right);
    }
  return c;
}

/// Both bodies in their halves, seen side on (the follower stands 0.7 m along +x, which the side
/// view puts to the right): the robot's grey covers ~3% of the 800x600 window and the follower's
/// colours ~0.8%; at least a third of that each, and three times what the other half has of it
/// (the robot's forearms reach into the right half, the follower's hands into the left).
bool showsBothBodies(const WindowCounts& c) {
  if (!c.window) return false;
  const double area = double(c.area());
  return c.robot_left >= 0.01 * area && c.robot_left >= 3 * c.robot_right &&
         c.follower_right >= 0.0025 * area && c.follower_right >= 3 * c.follower_left;
}

std::string describe(const WindowCounts& c) {
  if (!c.window) return "no window (all black)";
  return "window " + std::to_string(c.x1 - c.x0 + 1) + "x" + std::to_string(c.y1 - c.y0 + 1) +
         ", robot grey left/right " + std::to_string(c.robot_left) + "/" + std::to_string(c.robot_right) +
         ", follower left/right " + std::to_string(c.follower_left) + "/" + std::to_string(c.follower_right);
}

bool haveProgram(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

/// A 1-s HW trial with the follower (the study's default partner) into `out`.
std::vector<std::string> trialArgs(const fs::path& out) {
  return {DUET_CLI, "trial", "--signals", "HW", "--duration", "1", "--seed", "3", "--out", out.string()};
}

/// The files of two trial folders are equal, summary.json but for the invocation and wall time.
void expectSameTrialFolder(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(a)) names.push_back(e.path().filename().string());
  std::vector<std::string> other;
  for (const auto& e : fs::directory_iterator(b)) other.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::sort(other.begin(), other.end());
  ASSERT_EQ(names, other);
  ASSERT_FALSE(names.empty());
  for (const auto& f : names) {
    if (f == "summary.json") continue;
    EXPECT_TRUE(readText(a / f) == readText(b / f)) << f << " differs";
  }
  EXPECT_EQ(duet::test::summaryWithoutInvocation(a), duet::test::summaryWithoutInvocation(b));
}

/// The child of `parent` named `comm` (/proc/PID/stat: "PID (COMM) STATE PPID ..."), or -1.
pid_t findChild(pid_t parent, const std::string& comm) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string line = readText(entry.path() / "stat");
    const std::size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos || close < open) continue;
    char state = 0;
    long ppid = -1;
    if (std::sscanf(line.c_str() + close + 1, " %c %ld", &state, &ppid) == 2 && ppid == parent &&
        line.compare(open + 1, close - open - 1, comm) == 0)
      return pid_t(std::stol(line));
  }
  return -1;
}

/// What a visualized trial did: its exit, stdout and stderr, whether a screenshot showed both
/// bodies (and the last screenshot's counts), and the screen once duet had ended.
struct VisualizedRun {
  int status = 0;
  std::string log;
  bool seen = false;
  WindowCounts last, after;
};

/// Runs the 1-s trial with --visualize on `display` into `out`, taking screenshots until one
/// shows both bodies or duet ends. A quarter of real time: the 1.6-s trial (1 s of stepping and
/// the plan's holds) keeps its window up for at least 6 s of screenshots. With `close_window`,
/// the visualizer process is ended once both bodies were seen, as closing its window does.
VisualizedRun runVisualized(const std::string& display, const fs::path& out, const fs::path& scratch,
                            bool close_window) {
  VisualizedRun run;
  std::vector<std::string> args = trialArgs(out);
  args.insert(args.end(), {"--visualize", "--visualize-speed", "0.25"});
  setenv("DISPLAY", display.c_str(), 1);
  const pid_t duet = spawn(args, scratch / "duet.log");
  unsetenv("DISPLAY");
  if (duet <= 0) {
    run.log = "duet did not start";
    return run;
  }
  for (;;) {
    const bool ended = waitpid(duet, &run.status, WNOHANG) == duet;
    if (ended) break;
    if (run.seen) {
      if (close_window) {
        const pid_t viz = findChild(duet, "simbody-visuali");  // the name cut to 15 characters
        if (viz > 0) kill(viz, SIGTERM);
      }
      waitpid(duet, &run.status, 0);
      break;
    }
    const fs::path png = scratch / "shot.png";
    run.last = countBodies(screenshot(display, png));
    if (showsBothBodies(run.last)) {
      run.seen = true;
      // Kept beside the test for a look (build/tests/visualize_screenshot.png).
      std::error_code ec;
      if (!close_window) fs::copy_file(png, "visualize_screenshot.png", fs::copy_options::overwrite_existing, ec);
    }
  }
  run.log = readText(scratch / "duet.log");
  run.after = countBodies(screenshot(display, scratch / "after.png"));
  return run;
}

/// The same trial without the view (and without a display), written once per test process into
/// DIR/t of a folder that lives as long as the process.
const fs::path& plainTrial() {
  static const TempDir dir("visualize_plain");
  static bool done = false;
  if (!done) {
    const std::vector<std::string> args = trialArgs(dir.path() / "t");
    const auto r = duet::test::runCli({args.begin() + 1, args.end()});
    EXPECT_EQ(r.code, 0) << r.err;
    done = true;
  }
  return dir.path();
}

/// Fails the calling test (ASSERT in a void function) unless Xvfb and ffmpeg work on `x`.
void requireScreen(const Xvfb& x, const fs::path& dir) {
  ASSERT_TRUE(haveProgram("Xvfb")) << "Xvfb not found (Debian's xvfb)";
  ASSERT_TRUE(haveProgram("ffmpeg")) << "ffmpeg not found";
  ASSERT_FALSE(x.display().empty()) << "Xvfb did not start: " << readText(dir / "xvfb.log");
  const Image before = screenshot(x.display(), dir / "before.png");
  ASSERT_EQ(before.width, kScreenW) << "ffmpeg -f x11grab cannot grab " << x.display();
  ASSERT_FALSE(countBodies(before).window) << "the root window is not black before the trial";
}

TEST(Visualize, WindowShowsBothBodiesAndTheOutputsAreAsWithoutIt) {
  TempDir dir("visualize");
  const Xvfb x(dir.path() / "xvfb.log");
  ASSERT_NO_FATAL_FAILURE(requireScreen(x, dir.path()));
  const fs::path with = dir.path() / "with";
  const VisualizedRun run = runVisualized(x.display(), with, dir.path(), false);
  ASSERT_TRUE(WIFEXITED(run.status) && WEXITSTATUS(run.status) == 0) << "duet trial --visualize failed:\n" << run.log;
  EXPECT_TRUE(run.seen) << "no screenshot showed both bodies; the last: " << describe(run.last) << "\n" << run.log;
  // The window closed with the trial: the root is black again.
  EXPECT_FALSE(run.after.window) << "a window is still up after duet ended: " << describe(run.after);
  // The same trial without the view (and without a display) writes the same folder.
  expectSameTrialFolder(with, plainTrial() / "t");
}

TEST(Visualize, ClosingTheWindowEndsTheViewNotTheTrial) {
  TempDir dir("visualize_close");
  const Xvfb x(dir.path() / "xvfb.log");
  ASSERT_NO_FATAL_FAILURE(requireScreen(x, dir.path()));
  const fs::path with = dir.path() / "with";
  const VisualizedRun run = runVisualized(x.display(), with, dir.path(), true);
  ASSERT_TRUE(run.seen) << "no screenshot showed both bodies; the last: " << describe(run.last) << "\n" << run.log;
  ASSERT_TRUE(WIFEXITED(run.status) && WEXITSTATUS(run.status) == 0) << "duet trial --visualize failed:\n" << run.log;
  EXPECT_NE(run.log.find("live view: the window was closed; the trial ran on"), std::string::npos) << run.log;
  EXPECT_FALSE(run.after.window) << describe(run.after);
  expectSameTrialFolder(with, plainTrial() / "t");
}

TEST(Visualize, WithoutADisplayIsExit2WithOneLineAndNoFolder) {
  TempDir dir("visualize_nodisplay");
  const fs::path out = dir.path() / "t";
  // runCli unsets DISPLAY.
  const auto r = duet::test::runCli({"trial", "--signals", "HW", "--duration", "1", "--visualize", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--visualize"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Visualize, ADisplayWithNoServerIsExit2AndNoFolder) {
  TempDir dir("visualize_noserver");
  std::string display;
  {
    // A display number Xvfb found free, with the server gone again.
    const Xvfb x(dir.path() / "xvfb.log");
    ASSERT_FALSE(x.display().empty()) << "Xvfb did not start: " << readText(dir.path() / "xvfb.log");
    display = x.display();
  }
  const fs::path out = dir.path() / "t", err = dir.path() / "err";
  const std::string cmd = "env DISPLAY=" + display + " " + shellQuote(DUET_CLI) +
                          " trial --signals HW --duration 1 --visualize --out " + shellQuote(out.string()) +
                          " > /dev/null 2> " + shellQuote(err.string());
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(rc != -1 && WIFEXITED(rc)) << cmd;
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  // freeglut's own line from simbody-visualizer may come first; duet's is the last.
  std::string text = readText(err);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::string last = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  EXPECT_EQ(last.rfind("duet: --visualize: ", 0), 0u) << text;
  EXPECT_NE(last.find("DISPLAY=" + display), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Visualize, NegativeSpeedIsExit2) {
  TempDir dir("visualize_speed");
  const fs::path out = dir.path() / "t";
  const auto r = duet::test::runCli(
      {"trial", "--signals", "HW", "--duration", "1", "--visualize", "--visualize-speed", "-1", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--visualize-speed: -1 must be >= 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
