// Metrics of short simulated trials: the robot alone (the follower's metrics are null), and
// coupled trials with the follower, whose comfort and confidence come from what its body went
// through and from its own decisions, never from the signal set's name.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "duet/experiments/config.h"
#include "duet/experiments/metrics.h"
#include "duet/experiments/sweep.h"

#include "support/duet_test_support.h"

namespace {

using namespace duet::experiments;
using Settings = std::vector<std::pair<std::string, std::string>>;

const std::shared_ptr<const duet::robot::RobotModel>& model() { return duet::test::reemc(); }

/// A 6-s trial (the shortest the brief allows: 6 steps with the cue pauses) with `extra` keys.
TrialMetrics trialMetrics(const std::string& signals, Settings extra = {}) {
  extra.emplace_back("trial.duration_s", "6");
  TrialParams p = buildTrialParams(signals, "", {}, extra);
  RobotFrames frames;
  recordFrames(p, frames);
  const TrialResult r = runTrial(model(), p);
  return computeMetrics(r, p, frames);
}

void print(const std::string& what, const TrialMetrics& m) {
  const auto& c = *m.comfort_terms;
  auto v = [](const std::optional<double>& x) { return x ? std::to_string(*x) : std::string("null"); };
  std::cout << what << ": comfort " << v(m.comfort_proxy) << " confidence " << v(m.confidence_proxy) << " x_F "
            << v(c.force.x) << " x_J " << v(c.smoothness.x) << " x_E " << v(c.effort.x) << " x_W " << v(c.work.x)
            << " x_B " << v(c.balance.x) << " x_T " << v(c.timing.x) << "\n";
}

TEST(MetricsSim, RobotAloneHasNoFollowerMetricsAndNoForce) {
  const TrialMetrics m = trialMetrics("HD", {{"trial.partner", "none"}});
  EXPECT_EQ(m.partner, "none");
  EXPECT_FALSE(m.work_on_human_J);
  EXPECT_FALSE(m.human_hand_ldlj);
  EXPECT_FALSE(m.comfort_proxy);
  EXPECT_FALSE(m.confidence_proxy);
  EXPECT_FALSE(m.comfort_terms);
  EXPECT_FALSE(m.haptic_force.present);  // no partner: no hold force to compare with
  EXPECT_EQ(m.peak_force_N, 0.0);        // nothing touches the hands
  EXPECT_EQ(m.iso_margin_quasi_static_N, 140.0);
  EXPECT_TRUE(m.robot_hand_ldlj);
  const auto j = toJson(m);
  EXPECT_TRUE(j["comfort_proxy"].is_null());  // absent, not 0
  EXPECT_TRUE(j["confidence_proxy"].is_null());
  // HD moves the stepping side's hand delta_d per non-zero component (box_step.md): 0.05 m on
  // straight steps, 0.0707 m on diagonals, within the cue's 0.5 s before lift-off; 5 mm for
  // tracking.
  ASSERT_TRUE(m.haptic_displacement.present);
  EXPECT_GT(m.haptic_displacement.magnitude, 0.045);
  EXPECT_LT(m.haptic_displacement.magnitude, 0.0707 + 0.005);
  ASSERT_TRUE(m.haptic_displacement.agreement);
  EXPECT_GT(*m.haptic_displacement.agreement, 0.98);  // cos of a few degrees
  // The threshold (1 cm) is passed within the cue's 0.5 s before the lift-off.
  ASSERT_TRUE(m.cue_lead_time_s);
  EXPECT_GT(*m.cue_lead_time_s, 0.0);
  EXPECT_LT(*m.cue_lead_time_s, 0.5 + 0.03);
}

TEST(MetricsSim, EveryChannelIsMeasuredWithoutACue) {
  // NS: no cue, but the robot's body still moves: its sway over its feet before each step is the
  // visual channel the follower has (human/perception.h: sway), so it is measured, not zeroed.
  const TrialMetrics m = trialMetrics("NS");
  ASSERT_GE(m.robot_steps, 3);
  for (const CueChannel* c : {&m.haptic_displacement, &m.visual_torso, &m.visual_sway, &m.audio})
    EXPECT_TRUE(c->present);
  EXPECT_GT(m.visual_sway.detected_steps, 0);
  EXPECT_EQ(m.audio.detected_steps, 0);  // nothing was said
  ASSERT_TRUE(m.confidence_proxy);
  EXPECT_GT(*m.confidence_proxy, 0.0);  // the follower knows steps from the robot's body
}

TEST(MetricsSim, FollowerMetricsArePresentAndInRange) {
  for (const char* s : {"SD", "HW+SC", "HD+SC"}) {
    const TrialMetrics m = trialMetrics(s);
    ASSERT_EQ(m.partner, "human") << s;
    ASSERT_TRUE(m.comfort_proxy && m.confidence_proxy && m.comfort_terms && m.confidence_terms) << s;
    print(s, m);
    EXPECT_GE(*m.comfort_proxy, 0.0);
    EXPECT_LE(*m.comfort_proxy, 1.0);
    EXPECT_GE(*m.confidence_proxy, 0.0);
    EXPECT_LE(*m.confidence_proxy, 1.0);
    const ComfortTerms& c = *m.comfort_terms;
    // Every term is live from the recorded signals (the effort term was dead before issue 18).
    for (const ComfortTerm* t : c.all()) {
      ASSERT_TRUE(t->x) << s;
      EXPECT_GE(*t->x, 0.0) << s;
    }
    EXPECT_GT(c.hold_force_N[0], 0.0);
    EXPECT_EQ(m.confidence_terms->steps, m.robot_steps);
    EXPECT_TRUE(m.audio.lead_s) << s;  // speech in every window
  }
}

TEST(MetricsSim, AStifferArmFeelsMoreForceUnderADisplacementCue) {
  // A displacement cue moves the follower's hand: a stiffer arm resists it with more force
  // above its own hold (force = stiffness x displacement).
  const TrialMetrics soft = trialMetrics("HD", {{"human.arm_stiffness_scale", "1"}});
  const TrialMetrics stiff = trialMetrics("HD", {{"human.arm_stiffness_scale", "2"}});
  print("HD arm x1", soft);
  print("HD arm x2", stiff);
  ASSERT_TRUE(soft.comfort_terms->force.x && stiff.comfort_terms->force.x);
  EXPECT_GT(*stiff.comfort_terms->force.x, *soft.comfort_terms->force.x);
}

TEST(MetricsSim, AStrongerHandWrenchPushesAndPullsTheFollowerMore) {
  // f^d 0.5 -> 3 N: the admittance moves the cueing hand further (G_T f^d), so the follower
  // meets more force above its hold, more positive work on its hands, and more of that force
  // while it swings or has not decided yet (measured: x_F 0.82 -> 1.64, x_W 0.78 -> 1.29,
  // x_T 0.24 -> 0.53; at 3 N the drift also ends the trial in a safety stop, which
  // shortens the stepping time these are averaged over, so only the direction is asserted).
  const TrialMetrics soft = trialMetrics("HW", {{"signal.f_d", "0.5"}});
  const TrialMetrics hard = trialMetrics("HW", {{"signal.f_d", "3"}});
  print("HW 0.5 N", soft);
  print("HW 3 N", hard);
  const ComfortTerms &a = *soft.comfort_terms, &b = *hard.comfort_terms;
  ASSERT_TRUE(a.force.x && b.force.x && a.work.x && b.work.x && a.timing.x && b.timing.x);
  EXPECT_GT(*b.force.x, *a.force.x);
  EXPECT_GT(*b.work.x, *a.work.x);
  EXPECT_GT(*b.timing.x, *a.timing.x);
  EXPECT_LT(*hard.comfort_proxy, *soft.comfort_proxy);
}

TEST(MetricsSim, NumbingTouchLowersAHandCuesConfidenceNotACounts) {
  // With its eyes open the follower sees the robot's foot leave and where it goes, and that
  // settles its belief whatever it felt (posterior ~1 in every trial: docs/metrics.md), so touch
  // is tested with the eyes closed: then HW's legibility rests on touch, SC's on the count.
  const Settings eyes_closed = {{"human.visual", "off"}};
  Settings numb = eyes_closed;
  numb.push_back({"human.haptic", "off"});
  const double hw = *trialMetrics("HW", eyes_closed).confidence_proxy;
  const double hw_numb = *trialMetrics("HW", numb).confidence_proxy;
  const double sc = *trialMetrics("SC", eyes_closed).confidence_proxy;
  const double sc_numb = *trialMetrics("SC", numb).confidence_proxy;
  std::cout << "confidence (eyes closed) HW " << hw << " HW numb " << hw_numb << " SC " << sc << " SC numb " << sc_numb
            << "\n";
  // SC's count is heard: touch adds no cue to it, only the dance's own forces; they may tip a
  // step's hesitation or its review, one step of six at most: 1/6.
  EXPECT_NEAR(sc_numb, sc, 1.0 / 6);
  // Touch carries some of HW's steps (measured 0.087: the hand displacement is the only haptic
  // channel the follower reads, and HW's moves the hands little: docs/metrics.md); a numb
  // follower that cannot see has nothing that starts a step and misses them all.
  EXPECT_GT(hw, 0.0);
  EXPECT_LT(hw_numb, hw);
}

TEST(MetricsSim, ConfidenceWithoutACueOrWithADescriptionIsNoConstant) {
  for (const char* s : {"NS", "SD"}) {
    std::set<double> seen;
    for (const char* seed : {"1", "2", "3"}) seen.insert(*trialMetrics(s, {{"trial.seed", seed}}).confidence_proxy);
    EXPECT_GT(seen.size(), 1u) << s;
  }
}

TEST(MetricsSim, FamiliarityRaisesConfidence) {
  // The follower's prior over the next step grows with the steps it has danced (human/
  // perception.h familiarity); nothing in the metrics reads it.
  // With the eyes closed (the robot's feet settle every belief otherwise, see above), an SC
  // follower has the count, which names a step only as well as it knows the pattern.
  const double fresh =
      *trialMetrics("SC", {{"human.prior_exposure_steps", "0"}, {"human.visual", "off"}}).confidence_proxy;
  const double practised =
      *trialMetrics("SC", {{"human.prior_exposure_steps", "300"}, {"human.visual", "off"}}).confidence_proxy;
  std::cout << "confidence SC (eyes closed) fresh " << fresh << " practised " << practised << "\n";
  EXPECT_GT(practised, fresh);
}

}  // namespace
