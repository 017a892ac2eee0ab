// Leading signals: parsing, the cues generated from the box-step table, speech timing and the
// command order of method.md §6.
#include <gtest/gtest.h>

#include "duet/input_error.h"
#include "duet/robot/leading.h"

namespace {

using namespace duet::robot;

TEST(Signals, ParseIsCaseInsensitiveAndCanonical) {
  EXPECT_EQ(SignalSet::parse("hw+HD+tr").name(), "HW+HD+TR");
  EXPECT_EQ(SignalSet::parse("TR+HW").name(), "HW+TR");
  EXPECT_EQ(SignalSet::parse("ns").name(), "NS");
  EXPECT_TRUE(SignalSet::parse("SC+SD").hasSpeech());
  EXPECT_FALSE(SignalSet::parse("SC+SD").hasUpperBodyCue());
  for (const char* bad : {"XY", "HW+", "", "NS+HW", "HW+XX"}) {
    try {
      SignalSet::parse(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const duet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--signals"), std::string::npos) << e.what();
    }
  }
}

TEST(Signals, SpeechDurationFollowsTheRateModel) {
  SpeechParams p;  // 165 wpm + 0.15 s
  EXPECT_DOUBLE_EQ(calcSpeechDuration("", p), 0.0);
  EXPECT_NEAR(calcSpeechDuration("One", p), 60.0 / 165 + 0.15, 1e-12);
  EXPECT_NEAR(calcSpeechDuration("Step back and left", p), 4 * 60.0 / 165 + 0.15, 1e-12);
}

TEST(Signals, CuesFollowTheBoxStepTable) {
  LeadingParams p;
  p.signals = SignalSet::parse("HW+HD+TR+SC+SD");
  const LeadingSchedule s = scheduleBoxStep(6, p);
  // box_step.md: directions and the cueing side, TR signs (left foot forward: yaw -dq, ...).
  const double dir[6][2] = {{1, 0}, {1, -1}, {0, -1}, {-1, 0}, {-1, 1}, {0, 1}};
  const Foot foot[6] = {Foot::Left, Foot::Right, Foot::Left, Foot::Right, Foot::Left, Foot::Right};
  const double yaw[6] = {-0.1, 0.1, 0.0, -0.1, 0.1, 0.0};
  const char* text[6] = {"One. Step back", "Two. Step back and left", "Three. Step left",
                         "Four. Step forward", "Five. Step forward and right", "Six. Step right"};
  for (int k = 0; k < 6; ++k) {
    const StepCue& c = s.cues[std::size_t(k)];
    EXPECT_EQ(c.foot, foot[k]);
    EXPECT_DOUBLE_EQ(c.F_app[0], 1.5 * dir[k][0]);
    EXPECT_DOUBLE_EQ(c.F_app[1], 1.5 * dir[k][1]);
    EXPECT_EQ(c.F_app.tail<4>().norm(), 0.0);
    EXPECT_DOUBLE_EQ(c.hand_offset_m[0], 0.05 * dir[k][0]);
    EXPECT_DOUBLE_EQ(c.hand_offset_m[1], 0.05 * dir[k][1]);
    EXPECT_DOUBLE_EQ(c.torso_yaw_rad, yaw[k]) << "step " << k + 1;
    EXPECT_EQ(c.speech, text[k]);
  }
}

TEST(Signals, SequentialOrderDelaysEachStep) {
  LeadingParams p;
  p.signals = SignalSet::parse("HW+SD");
  GaitParams g;
  const LeadingSchedule s = scheduleBoxStep(6, p, g);
  for (const StepCue& c : s.cues) {
    const PlannedStep& step = s.plan.steps()[std::size_t(c.step_index)];
    const double speech = calcSpeechDuration(c.speech, p.speech);
    // cue, then speech, then the step: lift-off = onset + cue + speech.
    EXPECT_NEAR(c.speech_start_s - c.cue_onset_s, p.cue_motion_s, 1e-12);
    EXPECT_NEAR(step.t_liftoff - c.cue_onset_s, p.cue_motion_s + speech, 1e-12);
    EXPECT_NEAR(c.cue_end_s, step.t_landing, 1e-12);
  }
  // Each cycle starts at the previous landing.
  for (std::size_t k = 1; k < s.cues.size(); ++k)
    EXPECT_NEAR(s.cues[k].cue_onset_s, s.plan.steps()[k - 1].t_landing, 1e-12);
  // NS: no delay, the step rate is the gait's.
  LeadingParams ns;
  const LeadingSchedule n = scheduleBoxStep(3, ns, g);
  EXPECT_NEAR(n.plan.steps()[2].t_start - n.plan.steps()[1].t_start, g.step_s, 1e-12);
}

TEST(Signals, ConcurrentCueLeadsLiftOff) {
  LeadingParams p;
  p.signals = SignalSet::parse("HD+SC");
  p.mode = TimingMode::Concurrent;
  GaitParams g;
  const LeadingSchedule s = scheduleBoxStep(4, p, g);
  for (const StepCue& c : s.cues) {
    const PlannedStep& step = s.plan.steps()[std::size_t(c.step_index)];
    EXPECT_NEAR(step.t_liftoff - c.cue_onset_s, p.lead_s, 1e-12);
    EXPECT_NEAR(c.speech_start_s, c.cue_onset_s, 1e-12);
  }
  EXPECT_NEAR(s.plan.steps()[1].t_start - s.plan.steps()[0].t_start, g.step_s, 1e-12);
}

TEST(Signals, BadParametersNameTheKey) {
  auto expectKey = [](LeadingParams p, const char* key) {
    try {
      p.validate();
      ADD_FAILURE() << "accepted " << key;
    } catch (const duet::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key, 0), 0u) << e.what();
    }
  };
  LeadingParams p;
  p.f_d_N = -1;
  expectKey(p, "signal.f_d");
  p = LeadingParams{};
  p.delta_d_m = 0.31;
  expectKey(p, "signal.delta_d");
  p = LeadingParams{};
  p.torso_dq_rad = std::nan("");
  expectKey(p, "signal.torso_dq");
  EXPECT_THROW(parseTimingMode("parallel"), duet::InputError);
}

}  // namespace
