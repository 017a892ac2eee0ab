#pragma once
// What the parts of computeMetrics share (metrics.cpp, metrics_channels.cpp,
// metrics_comfort.cpp, metrics_confidence.cpp): the trial's robot steps, its sample times and
// force magnitudes, and the start hold and stepping time.

#include <Eigen/Dense>

#include <array>
#include <limits>
#include <vector>

#include "duet/experiments/metrics.h"

namespace duet::experiments::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Voluntary arm movement has its content below 10 Hz: smooth before differentiating.
constexpr double kSmoothingCutoffHz = 10;

/// One robot step that lifted off.
struct RobotStep {
  int step = 0;      ///< plan step, 1-based (as in events)
  int foot = 0;      ///< 0 left, 1 right: its side's hand cues
  int box_step = 1;  ///< 1..6
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();  ///< unit step direction (box_step.md), base frame
  double onset = 0;    ///< the step's cue onset (its cycle's start without a cue), s
  double begun = 0;    ///< when the step began for the follower matching (step_matching.cpp), s
  double liftoff = 0;
  double landing = kNaN;  ///< NaN: it never landed
  double length_m = kNaN; ///< planned (or measured) travel of the foot, m
};

/// The trial as the metrics read it.
struct MetricsInput {
  const TrialResult& r;
  const RobotFrames& frames;
  double rate = 100;
  std::vector<double> t;                      ///< sample times, s
  std::array<std::vector<double>, 2> f_norm;  ///< |wrist F/T force| per hand, per sample
  std::vector<RobotStep> robot_steps;         ///< lifted off, in order
  double hold_start = 1.0, hold_end = 0;      ///< the start hold, s
  double stepping_end = 0;                    ///< the last robot landing (or the run's end), s
  double follower_mass_kg = 0;                ///< the follower's body mass (human.mass_kg), kg
};

MetricsInput makeMetricsInput(const TrialResult& r, const TrialParams& p, const RobotFrames& frames);

std::size_t indexAt(const std::vector<double>& t, double time);
double rms(const std::vector<double>& v);

/// The legibility channels and cue_lead_time_s, cue_direction_agreement (metrics_channels.cpp).
void addChannels(const MetricsInput& in, TrialMetrics& m);
/// The comfort terms (metrics_comfort.cpp); needs the follower's samples.
ComfortTerms calcComfortTerms(const MetricsInput& in, std::optional<double> hand_jerk_ratio, bool safety_stop);
/// Mean of the present terms' values; 0 after a fall of either partner; nullopt when no term
/// could be measured.
std::optional<double> calcComfort(const ComfortTerms& c, bool fell);

/// The follower's steps as its events tell them (metrics_confidence.cpp).
struct FollowerStepRecord {
  double t_decision = 0, first_percept_t = kNaN, go_t = kNaN;
  double t_lift = kNaN;
  int decision_box = 0, commit_box = 0;
  double commit_posterior = kNaN, review_posterior = kNaN;
  /// At the decision: the chosen step's posterior; the committed step's (Commit's
  /// decided_posterior), which differs when the follower changed its step in swing.
  double decision_posterior = kNaN, decided_posterior = kNaN;
};
std::vector<FollowerStepRecord> findFollowerSteps(const std::vector<TrialEvent>& events);
/// Per robot step the follower step that answered it (index into `steps`), or -1: the same
/// rule as step_matching.cpp (the latest robot step begun at the follower's decision).
std::vector<int> matchToRobot(const std::vector<FollowerStepRecord>& steps, const std::vector<RobotStep>& robot);
/// The parts, and the trial's confidence (nullopt without robot steps).
ConfidenceTerms calcConfidenceTerms(const MetricsInput& in, std::optional<double>& confidence);

}  // namespace duet::experiments::detail
