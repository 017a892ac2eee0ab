// duet render end to end, with no display: the MP4 is what ffprobe says it should be, the
// frames are the same on a second run, a cue's force arrow is in the picture, and bad options
// exit 2 with one line and no output.

#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/duet_test_support.h"
#include "support/png_image.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using duet::test::CliRun;
CliRun run(const std::string& args) { return duet::test::runCliShell(args); }

std::string capture(const std::string& cmd) {
  std::string text;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return text;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  pclose(p);
  return text;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using duet::test::Image;
using duet::test::readPng;

/// Pixels of the HW cue arrow's orange (0.95, 0.55, 0.05) under any of the lights, or at less
/// strength through the hand (3/4): red well above green, almost no blue. Nothing else in the scene
/// has that hue (the right foot's footprint is orange too, but with blue above 70 even in shadow).
int countOrange(const Image& im) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    const int r = im.rgb[i], g = im.rgb[i + 1], b = im.rgb[i + 2];
    if (r > 110 && g > 35 && b < 60 && r - g > 40) ++n;
  }
  return n;
}

/// Pixels of the measured contact force arrows' red (0.85, 0.1, 0.1) under any of the lights:
/// green and blue under 0.4 of red. Nothing else in the scene has that hue (the follower's skin
/// is 0.87, 0.68, 0.55; the orange cue arrow and footprint have green above 0.55 of red).
int countRed(const Image& im) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    const int r = im.rgb[i], g = im.rgb[i + 1], b = im.rgb[i + 2];
    if (r > 90 && 10 * g < 4 * r && 10 * b < 4 * r) ++n;
  }
  return n;
}

fs::path outDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "duet_render_cli" / name;
  fs::remove_all(d);
  return d;
}

// 2 s of stepping (two steps; 5.2 s with the holds) at 320x180: a few seconds of work.
const std::string kTrial = "render --signals HW+SC --partner none --duration 2 --width 320 --height 180";

TEST(RenderCli, VideoHasTheTrialsDurationSizeAndRate) {
  const fs::path dir = outDir("video");
  const CliRun r = run(kTrial + " --fps 24 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "video.mp4"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "events.csv"));
  for (const auto& e : fs::directory_iterator(dir))  // no temporary left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const json probe = json::parse(capture("ffprobe -v error -print_format json -show_format -show_streams " +
                                         (dir / "video.mp4").string()));
  const json summary = json::parse(readFile(dir / "summary.json"));
  const double trial_s = summary.at("duration_s").get<double>();
  bool audio = false;
  for (const auto& s : probe.at("streams")) {
    if (s.at("codec_type") == "audio") audio = true;
    if (s.at("codec_type") != "video") continue;
    EXPECT_EQ(s.at("codec_name"), "h264");
    EXPECT_EQ(s.at("width").get<int>(), 320);
    EXPECT_EQ(s.at("height").get<int>(), 180);
    EXPECT_EQ(s.at("r_frame_rate"), "24/1");
    // Frames at 0, 1/24, ... up to the end of the trial: the video lasts the trial, +-1 frame.
    EXPECT_NEAR(std::stod(s.at("duration").get<std::string>()), trial_s, 1.0 / 24 + 1e-6);
  }
  // SC speaks ("One", ...): the speech is the audio track when espeak-ng is installed.
  if (std::system("espeak-ng --version >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(audio);
  }
}

TEST(RenderCli, SameTrialSameFramesAndArrowDuringCue) {
  const fs::path a = outDir("same_a"), b = outDir("same_b");
  const std::string args = kTrial + " --audio off --png-every 6 --out ";
  ASSERT_EQ(run(args + a.string()).code, 0);
  ASSERT_EQ(run(args + b.string()).code, 0);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(a / "frames")) {
    EXPECT_EQ(readFile(e.path()), readFile(b / "frames" / e.path().filename()))
        << e.path().filename() << " differs between two runs";
    ++compared;
  }
  EXPECT_GT(compared, 10);

  // The first cue (events.csv) starts at 1.6 s; HW pushes the left hand forward for the step.
  std::ifstream events(a / "events.csv");
  double cue_t = -1;
  for (std::string line; std::getline(events, line);)
    if (line.find(",cue,") != std::string::npos) {
      cue_t = std::stod(line);
      break;
    }
  ASSERT_GT(cue_t, 0);
  auto frameAt = [&](double t) {  // the PNG written nearest to t (every 6th of 30 fps)
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", int(std::lround(t * 30 / 6)) * 6);
    return readPng(a / "frames" / name);
  };
  const Image before = frameAt(0), during = frameAt(cue_t + 0.4);
  ASSERT_EQ(during.width, 320);
  EXPECT_EQ(countOrange(before), 0) << "arrow-coloured pixels before any cue";
  // The arrow (~0.15 m by 0.02 m, ~10 x 1.5 pixels at 320x180 from 3.6 m) lies along the
  // forearm in this side view, partly hidden by it: a few pixels show.
  const int orange = countOrange(during);
  EXPECT_GT(orange, 0) << "no cue arrow while the HW cue is applied";
  // The same trial with f^d = 0 applies no wrench: the same frame has no arrow pixels, so
  // those above are the cue's arrow.
  const fs::path c = outDir("same_zero_force");
  ASSERT_EQ(run(args + c.string() + " --set signal.f_d=0").code, 0);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", int(std::lround((cue_t + 0.4) * 30 / 6)) * 6);
  EXPECT_EQ(countOrange(readPng(c / "frames" / name)), 0) << "arrow pixels without an applied wrench";
}

TEST(RenderCli, BadOptionsExit2WithOneLineAndNoOutput) {
  const fs::path dir = outDir("bad");
  const std::string base = "render --signals HW --partner none --duration 1 --out " + dir.string();
  const std::pair<std::string, std::string> cases[] = {
      {" --width 0", "--width"},   {" --width 7681", "--width"}, {" --height -4", "--height"},
      {" --height 99999", "--height"}, {" --width 321", "--width"}, {" --fps 0", "--fps"},
      {" --fps -30", "--fps"},     {" --camera back", "--camera"}, {" --png-every -1", "--png-every"}};
  for (const auto& [args, option] : cases) {
    const CliRun r = run(base + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir)) << args << " left output behind";
  }
}

TEST(RenderCli, ContactForceArrowsComeFromTheSimulatedWrench) {
  // The red arrows show the wrist F/T's measured external force: with the follower holding the
  // robot's hands they are there, with the robot alone (no wrench on the hands) they are not.
  const std::string args = "render --signals HW --duration 2 --width 320 --height 180 --audio off --png-every 30 --out ";
  const fs::path with = outDir("wrench_human"), alone = outDir("wrench_none");
  ASSERT_EQ(run(args + with.string() + " --partner human").code, 0);
  ASSERT_EQ(run(args + alone.string() + " --partner none").code, 0);
  const json summary = json::parse(readFile(with / "summary.json"));
  const double peak = summary.at("hand").at("left").at("peak_force_N").get<double>();
  ASSERT_GT(peak, 1.0) << "the follower exerts no measured force on the robot's hand";
  int red_with = 0, red_alone = 0, frames = 0;
  for (const auto& e : fs::directory_iterator(with / "frames")) {
    red_with += countRed(readPng(e.path()));
    red_alone += countRed(readPng(alone / "frames" / e.path().filename()));
    ++frames;
  }
  ASSERT_GT(frames, 3);
  EXPECT_GT(red_with, 6 * frames) << "no contact force arrows with the follower holding the hands";
  EXPECT_EQ(red_alone, 0) << "contact force arrows without any contact";
}

}  // namespace
