// The follower's controller laws (human/balance.h, perception.h, kinematics.h) against
// analytic results, and its chains against the Simbody model built from the same body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "duet/constants.h"
#include "duet/coupling/human_partner.h"
#include "duet/human/balance.h"
#include "duet/human/follower.h"
#include "duet/human/kinematics.h"
#include "duet/human/perception.h"
#include "duet/human/speech.h"
#include "duet/multibody/builder.h"
#include "duet/robot/footsteps.h"
#include "duet/multibody/urdf_model.h"

namespace {

using namespace duet;
constexpr double kPi = 3.141592653589793;

human::BalanceController makeBalance(human::BalanceParams p = {}) {
  human::SoleShape sole;
  sole.center = {0.05, 0};
  sole.size = {0.25, 0.09};
  std::array<human::FootPose, 2> feet{human::FootPose{{0, 0.08}, 0}, human::FootPose{{0, -0.08}, 0}};
  return human::BalanceController(p, sole, feet, Eigen::Vector2d(0.05, 0));
}

TEST(FollowerBalance, DcmReferenceOfAStillPlanIsItsZmp) {
  auto b = makeBalance();
  // Feet still: the plan's ZMP is the sole centres' midpoint and xi_ref equals it exactly.
  EXPECT_LT((b.calcDcmReference(0.5) - Eigen::Vector2d(0.05, 0)).norm(), 1e-12);
}

TEST(FollowerBalance, AConstantPullShiftsTheDcmByFOverMOmegaK) {
  // xi' = w (xi - p) + F / (m w), p = p_ref + (1 + k/w)(xi - xi_ref): e -> F / (m w k).
  human::BalanceParams p;
  p.mass_kg = 65;
  p.com_height_m = 0.9;
  p.dcm_gain_per_s = 3;
  auto b = makeBalance(p);
  const Eigen::Vector2d F(5, 0);  // N, forward; small enough to keep the ZMP unclipped
  human::BalanceController::Output out;
  for (int k = 0; k < 5000; ++k) out = b.update(k * 1e-3, 1e-3, F);
  const double w = std::sqrt(kGravity / p.com_height_m);
  const double expected = F.x() / (p.mass_kg * w * p.dcm_gain_per_s);
  EXPECT_NEAR(out.dcm.x() - out.dcm_ref.x(), expected, 1e-3 * expected);  // converged, 5 s >> 1/k
  // At rest the COM sits where the ZMP balances the pull: w^2 (x - p) = -F / m.
  EXPECT_NEAR(out.com.x() - out.zmp.x(), -F.x() / (p.mass_kg * w * w), 1e-6);
}

TEST(FollowerBalance, AStepLiftsAndLandsOnTheTarget) {
  auto b = makeBalance();
  b.startStep(1, human::FootPose{{0.13, -0.08}, 0}, 0.0);
  bool lifted = false, landed = false;
  double t_lift = -1, t_land = -1;
  for (int k = 0; k < 2000; ++k) {
    const auto out = b.update(k * 1e-3, 1e-3, Eigen::Vector2d::Zero());
    if (out.liftoff) lifted = true, t_lift = k * 1e-3;
    if (out.landing) landed = true, t_land = k * 1e-3;
    if (out.swinging[1]) {
      EXPECT_GE(out.X_W_ankle[1].translation().z(), 0.07 - 1e-12);  // never below the ankle height
    }
  }
  ASSERT_TRUE(lifted && landed);
  EXPECT_NEAR(t_lift, b.params().weight_shift_s, 1.5e-3);
  EXPECT_NEAR(t_land - t_lift, b.params().swing_s, 1.5e-3);
  EXPECT_LT((b.feet()[1].p - Eigen::Vector2d(0.13, -0.08)).norm(), 1e-12);
}

// A target moved in swing keeps the path's timing and moves its aim smoothly to the new target
// by the landing: the ankle command's position and velocity stay continuous (C1) and the foot
// lands on the new target at the planned time.
TEST(FollowerBalance, ATargetMovedInSwingKeepsThePathSmooth) {
  auto b = makeBalance();
  b.startStep(1, human::FootPose{{0.13, -0.08}, 0}, 0.0);
  const double dt = 1e-3, t_move = b.params().weight_shift_s + 0.4 * b.params().swing_s;
  const human::FootPose moved{{-0.05, -0.20}, 0};
  Eigen::Vector2d before = Eigen::Vector2d::Zero(), step_before = Eigen::Vector2d::Zero();
  double max_step = 0, max_step_change = 0, t_land = -1;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    if (std::abs(t - t_move) < 0.5 * dt) ASSERT_TRUE(b.retarget(moved, t));
    const auto out = b.update(t, dt, Eigen::Vector2d::Zero());
    const Eigen::Vector2d p = out.X_W_ankle[1].translation().head<2>();
    if (k > 1 && out.swinging[1]) {
      max_step = std::max(max_step, (p - before).norm());
      max_step_change = std::max(max_step_change, ((p - before) - step_before).norm());
    }
    step_before = p - before;
    before = p;
    if (out.landing) t_land = t;
  }
  // Speed: the quintic's peak is 1.875x its mean; the path (0.13 m in 0.5 s) and the aim's
  // move (0.23 m in the last 0.3 s) give at most 0.49 + 1.43 m/s, 1.9 mm a tick; a jump to the
  // new path would be tens of millimetres. Acceleration: both quintics' peaks (5.77 D / T^2)
  // are under 20 m/s^2, 0.02 mm per tick squared; a velocity jump of the old kind (to rest) is
  // 0.5-1 mm.
  EXPECT_LT(max_step, 1.9e-3);
  EXPECT_LT(max_step_change, 0.1e-3);
  EXPECT_NEAR(t_land, b.params().weight_shift_s + b.params().swing_s, 1.5e-3);
  EXPECT_LT((b.feet()[1].p - moved.p).norm(), 1e-12);
}

// The foot may change before lift-off (the weight shift starts again towards the other stance
// foot), not after.
TEST(FollowerBalance, TheFootChangesBeforeLiftOffOnly) {
  auto b = makeBalance();
  b.startStep(1, human::FootPose{{0.13, -0.08}, 0}, 0.0);
  int lifted_foot = -1;
  double t_lift = -1;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    if (k == 100) EXPECT_TRUE(b.changeStep(0, human::FootPose{{0.13, 0.08}, 0}, t));
    const auto out = b.update(t, 1e-3, Eigen::Vector2d::Zero());
    if (out.liftoff) {
      lifted_foot = out.foot, t_lift = t;
      EXPECT_FALSE(b.changeStep(1, human::FootPose{{0.13, -0.08}, 0}, t + 1e-3));
    }
  }
  EXPECT_EQ(lifted_foot, 0);
  EXPECT_NEAR(t_lift, 0.1 + b.params().weight_shift_s, 1.5e-3);
  EXPECT_LT((b.feet()[0].p - Eigen::Vector2d(0.13, 0.08)).norm(), 1e-12);
}

// The legs' pelvis command turns against the measured tilt by the gain, about the tilt's own
// axis, and keeps the walking yaw: the measured pelvis rolled 0.05 rad and pitched 0.03 rad at
// yaw pi (the follower facing the robot).
TEST(FollowerBalance, PelvisCommandTiltsAgainstTheMeasuredTilt) {
  const double yaw = 3.141592653589793;
  const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_tilt = (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitY())).toRotationMatrix();
  const Eigen::Matrix3d measured = R_tilt * R_yaw;
  const Eigen::Vector3d z_measured = measured.col(2);
  const double tilt = std::acos(z_measured.z());
  for (double gain : {0.0, 0.5, 1.0, 2.0}) {
    const Eigen::Matrix3d c = human::calcPelvisOrientationCommand(yaw, measured, gain);
    const Eigen::Vector3d z = c.col(2);
    EXPECT_NEAR(std::acos(z.z()), gain * tilt, 1e-12) << gain;  // tilted by gain x the angle
    if (gain > 0) {                                                // ... the other way
      const Eigen::Vector2d away = -z_measured.head<2>().normalized();
      EXPECT_NEAR(z.head<2>().normalized().dot(away), 1.0, 1e-12) << gain;
    }
    // The tilt is about a horizontal axis: the heading (x projected, as seen from above) stays.
    const Eigen::Matrix3d untilted = Eigen::Quaterniond::FromTwoVectors(z, Eigen::Vector3d::UnitZ()) * c;
    EXPECT_NEAR(std::remainder(std::atan2(untilted(1, 0), untilted(0, 0)) - yaw, 2 * yaw), 0.0, 1e-12) << gain;
  }
}

TEST(FollowerPerception, DetectsAForceChangeAboveThresholdAfterItsDelay) {
  human::PerceptionParams p;
  p.force.enabled = true;  // off by default (docs/follower.md)
  p.force.delay_sd_s = 0;
  p.attend_after_s = 0;
  human::Perception per(p, coupling::followerBoxStep(), 7);
  human::WorldCues w;
  for (int k = 0; k <= 1000; ++k) {
    w.t = k * 1e-3;
    // A 0.4 N change on the right hand first (below the 0.5 N threshold), then 2 N at t = 0.5 s.
    w.hand_force[1] = Eigen::Vector2d(w.t >= 0.5 ? 2.0 : (w.t >= 0.2 ? 0.4 : 0.0), 0);
    per.observe(w);
  }
  // The crossing is read at the threshold (level 1); the change it jumped to, at its size on
  // the next tick (the same episode).
  const auto percepts = per.takePercepts(10);
  ASSERT_EQ(percepts.size(), 2u);
  EXPECT_EQ(percepts[0].channel, duet::human::PerceptChannel::Force);
  EXPECT_EQ(percepts[0].level, 1);
  EXPECT_GT(percepts[1].level, 1);
  EXPECT_NEAR(percepts[1].t_stimulus - percepts[0].t_stimulus, 1e-3, 1e-9);
  EXPECT_EQ(percepts[1].t_episode, percepts[0].t_stimulus);
  EXPECT_NEAR(percepts[0].t_stimulus, 0.5 + p.haptic_hold_s, 1.5e-3);  // after the hold, to the tick
  EXPECT_NEAR(percepts[0].t - percepts[0].t_stimulus, p.force.delay_s, 1e-12);
  // A push towards +x on the follower's right hand: box step 1 (right foot, +x) is the likeliest.
  const auto& l = percepts[0].likelihood;
  EXPECT_EQ(std::max_element(l.begin(), l.end()) - l.begin(), 0);
}

// The hand-spacing channel: one hand pushed 20 mm towards the other (as HW's cue for a side
// step pushes it) is felt after the hold and the delay, and favours the side steps whose cue
// pushes the hands together (box steps 3 and 6); both hands moving together (the partners'
// sway) is not felt.
TEST(FollowerPerception, FeelsAHandPushedTowardsTheOther) {
  human::PerceptionParams p;
  p.displacement.delay_sd_s = 0;
  p.attend_after_s = 0;
  auto run = [&](bool together) {
    human::Perception per(p, coupling::followerBoxStep(), 5);
    human::WorldCues w;
    w.follower_left = Eigen::Vector2d(0, -1);  // the follower faces -x
    for (int k = 0; k <= 1500; ++k) {
      w.t = k * 1e-3;
      const double s = w.t >= 0.5 ? 0.02 : 0.0;
      w.hand_offset[0] = Eigen::Vector2d(0.35, -0.23 + (together ? 0 : s));  // left hand, W
      w.hand_offset[1] = Eigen::Vector2d(0.35, 0.23 + (together ? -s : s));   // right hand
      per.observe(w);
    }
    return per.takePercepts(10);
  };
  const auto sway = run(false);
  EXPECT_TRUE(sway.empty());
  const auto cue = run(true);
  ASSERT_EQ(cue.size(), 1u);
  EXPECT_EQ(cue[0].channel, duet::human::PerceptChannel::Displacement);
  EXPECT_NEAR(cue[0].t_stimulus, 0.5 + p.haptic_hold_s, 1.5e-3);
  EXPECT_NEAR(cue[0].t - cue[0].t_stimulus, p.displacement.delay_s, 1e-12);
  // Steps whose cues move the spacing alike are alike: the side steps 3 and 6 push the hands
  // together, the diagonals 2 and 5 pull them apart (by cos 45 deg), forward and back (1, 4)
  // are along the arms. At this seed the reading is on the side steps' side of the midpoints.
  const auto& l = cue[0].likelihood;
  EXPECT_EQ(l[2], l[5]);
  EXPECT_EQ(l[1], l[4]);
  EXPECT_EQ(l[0], l[3]);
  EXPECT_EQ(l[2], 1.0);
  EXPECT_GT(l[0], l[1]);
}

// A reading's evidence is the Gaussian of the reading about each step's prediction, level x
// sigma along its direction (d' = 1 at threshold): the closed form, scaled to a largest of 1.
TEST(FollowerPerception, ReadingLikelihoodIsTheGaussianAboutEachPrediction) {
  const double sigma = 0.02;
  const Eigen::Vector2d x(0.05, -0.01);
  const std::vector<Eigen::Vector2d> predicted{{1, 0}, {0, 1}, {0, 0}, {-1, 0}};
  const auto l = human::calcReadingLikelihood(x, sigma, 3, predicted);
  ASSERT_EQ(l.size(), 4u);
  std::vector<double> expected;
  for (const auto& d : predicted) expected.push_back(std::exp(-(x - 3 * sigma * d).squaredNorm() / (2 * sigma * sigma)));
  const double top = *std::max_element(expected.begin(), expected.end());
  for (std::size_t h = 0; h < 4; ++h) EXPECT_NEAR(l[h], expected[h] / top, 1e-12) << h;
  EXPECT_EQ(l[0], 1.0);  // (0.06, 0) is the nearest prediction
}

// A torso turn growing to 4.5 thresholds is read once at each threshold it passes: levels
// 1..4, at the times the signal passes them, all of one episode. Each reading's noise has the
// threshold as its SD (recovered from the likelihood ratio of a step turning left against one
// turning right, ln(l+/l-) = 2 k x_read / sigma): over 2000 seeds its SD is the threshold
// within 5 % (the sampling error of an SD of 8000 draws is 0.8 %).
TEST(FollowerPerception, AGrowingSignalIsReadAtEachThresholdWithThresholdNoise) {
  human::PerceptionParams p;
  p.attend_after_s = 0;
  p.baseline_tau_s = 1e9;  // a still baseline: the change is the yaw itself
  p.sway.enabled = p.feet.enabled = p.displacement.enabled = false;
  const double sigma = p.torso.threshold;
  const auto pattern = coupling::followerBoxStep();
  int plus = -1, minus = -1;  // a step whose torso change is + and one whose change is -
  for (int h = 0; h < 6; ++h) {
    const int change = pattern[std::size_t(h)].torso_yaw_sign - pattern[std::size_t((h + 5) % 6)].torso_yaw_sign;
    if (change > 0 && plus < 0) plus = h;
    if (change < 0 && minus < 0) minus = h;
  }
  ASSERT_GE(plus, 0);
  ASSERT_GE(minus, 0);
  double sum2 = 0;
  int n = 0;
  for (unsigned seed = 1; seed <= 2000; ++seed) {
    human::Perception per(p, pattern, seed);
    human::WorldCues w;
    for (int k = 0; k <= 1000; ++k) {
      w.t = k * 1e-3;
      w.robot_torso_yaw = 4.5 * sigma * std::min(1.0, w.t / 0.9);  // thresholds passed at 0.2 k s
      per.observe(w);
    }
    const auto percepts = per.takePercepts(10);
    ASSERT_EQ(percepts.size(), 4u);
    for (int k = 1; k <= 4; ++k) {
      const auto& pc = percepts[std::size_t(k - 1)];
      ASSERT_EQ(pc.level, k);
      if (seed == 1) {
        EXPECT_NEAR(pc.t_stimulus, 0.2 * k, 1.5e-3);  // the first tick past k thresholds
        EXPECT_EQ(pc.t_episode, percepts[0].t_stimulus);
      }
      const double x_read = std::log(pc.likelihood[std::size_t(plus)] / pc.likelihood[std::size_t(minus)]) * sigma / (2 * k);
      const double signal = 4.5 * sigma * std::min(1.0, pc.t_stimulus / 0.9);
      sum2 += (x_read - signal) * (x_read - signal);
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.05 * sigma);
}

TEST(FollowerPerception, ADisabledChannelSeesNothingAndSeedsRepeat) {
  human::PerceptionParams p;
  p.attend_after_s = 0;
  auto run = [&](bool enabled, unsigned seed) {
    human::PerceptionParams q = p;
    q.force.enabled = q.displacement.enabled = enabled;
    human::Perception per(q, coupling::followerBoxStep(), seed);
    human::WorldCues w;
    for (int k = 0; k <= 1000; ++k) {
      w.t = k * 1e-3;
      w.hand_force[0] = Eigen::Vector2d(0, w.t >= 0.5 ? -3.0 : 0.0);
      per.observe(w);
    }
    return per.takePercepts(10);
  };
  EXPECT_TRUE(run(false, 1).empty());
  const auto a = run(true, 3), b = run(true, 3);
  ASSERT_EQ(a.size(), 2u);  // the crossing, and the jump's size on the next tick
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].likelihood, b[i].likelihood);
  }
}

// The follower ties each percept to the robot step under way when it happened: the robot steps
// it has seen end (a robot foot that left its place at rest again). A foot that only jitters
// in place (below the 2 cm travel threshold) ends no step.
TEST(FollowerPerception, CountsRobotLandingsAfterADeparture) {
  human::PerceptionParams p;
  p.attend_after_s = 0;
  human::Perception per(p, coupling::followerBoxStep(), 1);
  human::WorldCues w;
  w.robot_feet = {Eigen::Vector2d(0, duet::robot::kHipHalfSpacing_m), Eigen::Vector2d(0, -duet::robot::kHipHalfSpacing_m)};
  double t_rest = -1;
  for (int k = 0; k <= 3000; ++k) {
    w.t = k * 1e-3;
    // Right foot: 5 mm jitter at 0.3-0.5 s, then a 0.13 m step over 1.0-1.6 s.
    const double jitter = w.t > 0.3 && w.t < 0.5 ? 0.005 * std::sin(60 * w.t) : 0;
    const double s = std::clamp((w.t - 1.0) / 0.6, 0.0, 1.0);
    w.robot_feet[1] = Eigen::Vector2d(0.13 * s * s * (3 - 2 * s) + jitter, -duet::robot::kHipHalfSpacing_m);
    per.observe(w);
    if (t_rest < 0 && per.countRobotLandings(w.t) == 1) t_rest = w.t;
  }
  EXPECT_EQ(per.countRobotLandings(0.9), 0);  // the jitter is no step
  EXPECT_EQ(per.countRobotLandings(3.0), 1);
  // At rest (< 1 cm/s) within a few ms of the step's end: the smoothstep's speed falls below
  // 1 cm/s 1.5% of its duration (9 ms) before it.
  EXPECT_NEAR(t_rest, 1.6, 0.012);
}

// Speech (human/speech.h). The follower hears what the robot says (robot::boxStepTable()'s
// count words and SD phrases) through its own lexicon, in its own frame.

/// One sentence heard at 2 s for 1 s by a follower facing `yaw`; its percept (none: empty).
std::vector<human::Percept> hearSentence(const std::string& words, double yaw, human::PerceptionParams p = {},
                                         double familiarity = 1) {
  p.attend_after_s = 0;
  p.audio.delay_sd_s = 0;
  human::Perception per(p, coupling::followerBoxStep(), 11);
  per.setHeading(yaw);
  per.setFamiliarity(familiarity);
  per.hear({2.0, 1.0, words});
  return per.takePercepts(1e9);
}

// Each SD phrase names its own pattern step only for a follower facing the robot (-x, yaw pi):
// likelihood 1 there, speech_error_rate elsewhere. Facing +x, the same words name the mirrored
// step (forward/back and left/right swapped: box step k <-> k + 3), so the frame is the
// follower's own, not a constant.
TEST(FollowerSpeech, EachDescriptionNamesItsOwnStepInTheFollowersFrame) {
  human::PerceptionParams p;
  p.speech_error_rate = 0;  // no mishearing: the likelihood is the closed form
  const double e = 0.02;    // for the closed form's "others"
  const auto& table = robot::boxStepTable();
  for (int facing = 0; facing < 2; ++facing) {
    const double yaw = facing == 0 ? kPi : 0.0;
    for (std::size_t k = 0; k < table.size(); ++k) {
      const std::size_t named = facing == 0 ? k : (k + 3) % 6;
      std::vector<human::Word> dirs;
      for (const std::string& w : human::splitWords(table[k].follower_phrase))
        if (auto word = human::lookUpWord(w)) dirs.push_back(*word);
      const auto l = human::calcDescriptionLikelihood(dirs, coupling::followerBoxStep(),
                                                      Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), e);
      const auto heard = hearSentence(table[k].follower_phrase, yaw, p);
      ASSERT_EQ(heard.size(), 1u) << table[k].follower_phrase;
      for (std::size_t h = 0; h < 6; ++h) {
        EXPECT_EQ(l[h], h == named ? 1.0 : e) << table[k].follower_phrase << " facing " << yaw << " step " << h;
        EXPECT_EQ(heard[0].likelihood[h], h == named ? 1.0 : 0.0) << table[k].follower_phrase;
      }
    }
  }
}

// Case, punctuation and function words carry nothing; the words are spread evenly over the
// sentence and the percept's stimulus is the end of the last content word, its arrival that
// plus the audio delay; a sentence without a content word gives no percept.
TEST(FollowerSpeech, TheLastContentWordTimesThePercept) {
  EXPECT_EQ(human::splitWords("One. Step BACK, and left!"),
            (std::vector<std::string>{"one", "step", "back", "and", "left"}));
  EXPECT_FALSE(human::lookUpWord("step"));
  EXPECT_FALSE(human::lookUpWord("and"));
  ASSERT_TRUE(human::lookUpWord("Backward"));
  EXPECT_TRUE(*human::lookUpWord("Backward") == *human::lookUpWord("back"));
  human::PerceptionParams p;
  const auto a = hearSentence("Three, and step", kPi, p);  // the content word is the first of 3
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0].t_stimulus, 2.0 + 1.0 / 3, 1e-12);
  EXPECT_NEAR(a[0].t - a[0].t_stimulus, p.audio.delay_s, 1e-12);
  const auto b = hearSentence("One. Step back", kPi, p);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].t_stimulus, 3.0, 1e-12);
  EXPECT_TRUE(hearSentence("Step and step.", kPi, p).empty());
  EXPECT_TRUE(hearSentence("", kPi, p).empty());
}

// A count names its pattern step only to someone who knows the pattern: flat at familiarity 0,
// at 1 the step's likelihood 1 and the others' speech_error_rate.
TEST(FollowerSpeech, ACountTellsAsMuchAsTheFollowerKnowsThePattern) {
  human::PerceptionParams p;
  p.speech_error_rate = 0.02;
  for (double f : {0.0, 0.5, 1.0}) {
    const auto l = human::calcCountLikelihood(3, 6, f, p.speech_error_rate);
    for (std::size_t h = 0; h < 6; ++h)
      EXPECT_NEAR(l[h], h == 2 ? 1.0 : 1 - (1 - p.speech_error_rate) * f, 1e-15) << f;
  }
  p.speech_error_rate = 0;  // the percept without mishearing
  const auto flat = hearSentence("Three", kPi, p, 0.0);
  ASSERT_EQ(flat.size(), 1u);
  for (double v : flat[0].likelihood) EXPECT_EQ(v, 1.0);
  const auto sharp = hearSentence("Three", kPi, p, 1.0);
  ASSERT_EQ(sharp.size(), 1u);
  for (std::size_t h = 0; h < 6; ++h) EXPECT_EQ(sharp[0].likelihood[h], h == 2 ? 1.0 : 0.0);
}

// Mishearing acts on words within their closed set: over N sentences, a count is heard as
// another count, and "back" as "forward", at speech_error_rate (binomial, within 4 SD: a false
// failure once in ~16000 runs), and never as a word outside its set.
TEST(FollowerSpeech, MishearingStaysInTheWordsSetAtItsRate) {
  human::PerceptionParams p;
  p.attend_after_s = 0;
  p.speech_error_rate = 0.1;  // high enough for a tight check in N sentences
  const int N = 20000;
  human::Perception per(p, coupling::followerBoxStep(), 3);
  per.setHeading(kPi);
  per.setFamiliarity(1);
  std::array<int, 6> counts{};  // the step each heard "Three" names
  std::array<int, 6> backs{};   // the step each heard "Step back" names
  for (int i = 0; i < N; ++i) {
    per.hear({10.0 * i, 1.0, "Three"});
    per.hear({10.0 * i + 5, 1.0, "Step back"});
    const auto heard = per.takePercepts(1e9);
    ASSERT_EQ(heard.size(), 2u);
    for (int j = 0; j < 2; ++j) {
      const auto& l = heard[std::size_t(j)].likelihood;
      ASSERT_EQ(std::count(l.begin(), l.end(), 1.0), 1);  // one step named: a word of the set
      (j == 0 ? counts : backs)[std::size_t(std::max_element(l.begin(), l.end()) - l.begin())]++;
    }
  }
  const double e = p.speech_error_rate, sd = std::sqrt(N * e * (1 - e));
  EXPECT_NEAR(N - counts[2], N * e, 4 * sd);
  for (std::size_t h = 0; h < 6; ++h) {  // the other five counts alike
    if (h == 2) continue;
    EXPECT_NEAR(counts[h], N * e / 5, 4 * std::sqrt(N * e / 5 * (1 - e / 5))) << h;
  }
  EXPECT_NEAR(backs[3], N * e, 4 * sd);  // "forward": box step 4
  EXPECT_EQ(backs[0] + backs[3], N);     // only back or forward
}

// The follower in isolation: its controller fed hand-made world cues (no simulation), the
// measured COM its own plan's, standing facing the robot (-x) as the co-simulation places it.
struct LoneFollower {
  explicit LoneFollower(human::FollowerParams p = {}) : body(human::HumanBody::build({1.70, 65, human::Sex::Female})) {
    p.perception.attend_after_s = 0;
    const auto names = human::revoluteJoints(body);
    X_WP.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X_WP.translation() << 0.7, 0, 0.9;
    com = Eigen::Vector3d(0.7, 0, 0.85);
    p.balance.com_height_m = com.z();
    follower = std::make_unique<human::Follower>(
        body, p, coupling::followerBoxStep(), 5, Eigen::VectorXd::Zero(int(names.size())),
        std::array<human::FootPose, 2>{human::FootPose{{0.7, -0.1}, kPi}, human::FootPose{{0.7, 0.1}, kPi}}, com, X_WP);
    cues.follower_left = Eigen::Vector2d(0, -1);
    cues.robot_feet = {Eigen::Vector2d(0, 0.1), Eigen::Vector2d(0, -0.1)};
  }
  /// One 2-ms tick at t with `cues`; its events are appended to `events`.
  void tick(double t) {
    human::FollowerInput in;
    in.t = t;
    in.q = Eigen::VectorXd::Zero(int(human::revoluteJoints(body).size()));
    in.X_W_pelvis = X_WP;
    in.com = com;
    in.cues = cues;
    const auto out = follower->update(in, 2e-3);
    com.head<2>() = out.balance.com;
    events.insert(events.end(), out.events.begin(), out.events.end());
  }
  const human::FollowerEvent* find(human::FollowerEventKind k) const {
    for (const auto& e : events)
      if (e.kind == k) return &e;
    return nullptr;
  }
  human::HumanBody body;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Eigen::Vector3d com;
  std::unique_ptr<human::Follower> follower;
  human::WorldCues cues;
  std::vector<human::FollowerEvent> events;
};

// With human.audio off the follower perceives no sentence, so a hand cue still starts its step
// (a sentence it did not hear used to mark the robot as speaking before its steps, and hand cues
// then started none). With audio on, the same sentence's percept starts it instead.
TEST(FollowerSpeech, UnheardSpeechLeavesHandCuesToStartTheStep) {
  for (bool audio : {false, true}) {
    human::FollowerParams p;
    p.perception.audio.enabled = audio;
    LoneFollower f(p);
    for (int k = 0; k <= 1000; ++k) {
      const double t = k * 2e-3;
      if (k == 100) f.follower->hear({t, 0.5, "One"});
      // From 0.5 s the follower's left hand is pushed 2 cm towards its right (a hand cue).
      const double s = t >= 0.5 ? 0.02 : 0.0;
      f.cues.hand_offset[0] = Eigen::Vector2d(0.35, -0.23 + s);
      f.cues.hand_offset[1] = Eigen::Vector2d(0.35, 0.23);
      f.tick(t);
    }
    const auto* d = f.find(human::FollowerEventKind::Decision);
    ASSERT_NE(d, nullptr) << audio;
    EXPECT_EQ(d->channel, audio ? human::PerceptChannel::Audio : human::PerceptChannel::Displacement);
    // Hesitation's start: the first percept of the window (the hand cue: 0.5 s + hold + delay).
    const auto& pp = p.perception;
    EXPECT_NEAR(d->first_percept_t, 0.5 + pp.haptic_hold_s + pp.displacement.delay_s, 3e-3 + 4 * pp.displacement.delay_sd_s);
    EXPECT_LE(d->first_percept_t, d->t);
    // Deliberation's start: the percept that let it go. Without audio the hand cue itself; with
    // it the count, which the hand cue (felt first) waited for.
    if (audio) EXPECT_GT(d->go_t, d->first_percept_t + 0.05);
    else EXPECT_EQ(d->go_t, d->first_percept_t);
    EXPECT_LE(d->go_t, d->t);
  }
}

// Review: the follower's belief in a step it took, with the evidence about the robot's step
// that arrived after it committed (confidence = P(correct | evidence), Pouget, Drugowitsch &
// Kepecs 2016). The robot's base sways over its left foot (its right foot will step: box steps
// 2, 4 or 6); the follower takes step 2 (the first of those; it expected step 1, so it waits).
// Once it has committed, the robot's right foot is seen moving: along step 2's displacement its
// review rises above its commit posterior; moving +x (box step 1, its left foot's step; the
// follower stepped wrong) it falls (on errors confidence falls as evidence strengthens,
// Sanders, Hangya & Kepecs 2016).
TEST(FollowerReview, LaterEvidenceRaisesARightStepAndLowersAWrongOne) {
  const auto pattern = coupling::followerBoxStep();
  for (bool right : {true, false}) {
    LoneFollower f;
    const Eigen::Vector2d move = right ? pattern[1].displacement : pattern[0].displacement;
    const int foot = right ? 1 : 0;  // the robot foot seen moving
    double t_commit = -1;
    for (int k = 0; k <= 1500; ++k) {
      const double t = k * 2e-3;
      f.cues.robot_base_offset = Eigen::Vector2d(0, t >= 0.3 ? 0.03 : 0.0);
      if (t_commit < 0 && f.find(human::FollowerEventKind::Commit)) t_commit = t;
      const double s = t_commit < 0 ? 0 : std::clamp((t - t_commit) / 0.5, 0.0, 1.0);
      f.cues.robot_feet[std::size_t(foot)] = Eigen::Vector2d(0, foot == 0 ? 0.1 : -0.1) + s * move;
      f.tick(t);
    }
    EXPECT_EQ(f.find(human::FollowerEventKind::Review), nullptr);  // one step: reviewed at the end
    const auto last = f.follower->finish(3.0);
    ASSERT_EQ(last.size(), 1u);
    const auto* commit = f.find(human::FollowerEventKind::Commit);
    ASSERT_NE(commit, nullptr);
    EXPECT_EQ(commit->step, 1);  // box step 2
    const auto& review = last[0];
    EXPECT_EQ(review.kind, human::FollowerEventKind::Review);
    EXPECT_EQ(review.step, commit->step);
    EXPECT_EQ(review.t, 3.0);
    if (right) {
      EXPECT_GT(review.confidence, commit->confidence);
    } else {
      EXPECT_LT(review.confidence, commit->confidence);
    }
    std::cout << (right ? "right" : "wrong") << " step: commit " << commit->confidence << ", review "
              << review.confidence << "\n";
    EXPECT_TRUE(f.follower->finish(3.1).empty());  // reviewed once
  }
}

// The decision bound: certainty when the leader's timing is first perceived, chance (0.5
// between two feet) at the slack and after it, linear between; no slack (or none known yet):
// chance at once.
TEST(FollowerDecision, TheBoundCollapsesLinearlyFromCertaintyToChanceOverTheSlack) {
  EXPECT_EQ(human::calcDecisionBound(0, 0.2), 1.0);
  EXPECT_NEAR(human::calcDecisionBound(0.05, 0.2), 0.875, 1e-15);
  EXPECT_NEAR(human::calcDecisionBound(0.1, 0.2), 0.75, 1e-15);
  EXPECT_EQ(human::calcDecisionBound(0.2, 0.2), 0.5);
  EXPECT_EQ(human::calcDecisionBound(0.3, 0.2), 0.5);
  EXPECT_EQ(human::calcDecisionBound(0.01, -0.05), 0.5);
  EXPECT_EQ(human::calcDecisionBound(0.01, std::numeric_limits<double>::quiet_NaN()), 0.5);
  // Its rate: -0.5 / slack per second.
  EXPECT_NEAR((human::calcDecisionBound(0.11, 0.4) - human::calcDecisionBound(0.1, 0.4)) / 0.01, -0.5 / 0.4, 1e-9);
}

TEST(FollowerDecision, FamiliarityGrowsTowardsOneAndSharpensThePrior) {
  human::PerceptionParams p;
  p.familiarity0 = 0.2;
  p.learning_steps = 60;
  EXPECT_NEAR(human::Decision::familiarity(p, 0), 0.2, 1e-12);
  EXPECT_NEAR(human::Decision::familiarity(p, 60), 1 - 0.8 * std::exp(-1.0), 1e-12);
  human::Decision d(p, 6);
  d.reset(2, 0.0);
  EXPECT_NEAR(d.confidence(), 1.0 / 6, 1e-12);  // unfamiliar: uniform
  d.reset(2, 1.0);
  EXPECT_EQ(d.best(), 2);
  EXPECT_GT(d.confidence(), 0.6);
}

TEST(FollowerKinematics, ChainsMatchTheSimbodyModelAndIkConverges) {
  const auto body = human::HumanBody::build({1.70, 65, human::Sex::Female});
  const auto urdf = multibody::UrdfModel::loadString(body.toUrdf(), "follower");
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  multibody::BuildOptions o;
  o.weld_root = true;
  const auto built = multibody::buildMultibody(urdf, matter, o);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  const auto leg = human::JointChain::between(body, "pelvis", "right_foot");
  Eigen::VectorXd q(leg.size());
  q << 0.3, -0.1, 0.2, 0.7, 0.25, 0.05;
  for (int i = 0; i < leg.size(); ++i)
    matter.getMobilizedBody(built.joint(leg.jointNames()[std::size_t(i)]).body).setOneQ(s, 0, q[i]);
  system.realize(s, SimTK::Stage::Position);
  const auto& foot = built.link("right_foot");
  const SimTK::Transform X = matter.getMobilizedBody(foot.body).getBodyTransform(s) * foot.X_BL;
  const Eigen::Isometry3d X_chain = leg.calcTipPose(q);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(X_chain.translation()[i], X.p()[i], 1e-12);
  // IK back to that pose from the zero posture.
  const auto ik = leg.solve(X_chain, Eigen::Vector3d::Zero(), Eigen::VectorXd::Constant(6, 0.1), 50);
  EXPECT_LT(ik.position_error_m, 1e-9);
  EXPECT_LT(ik.rotation_error_rad, 1e-9);
}

}  // namespace
