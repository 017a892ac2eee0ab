#pragma once
// steps.csv (docs/outputs.md): one row per robot step that lifted off, with its cue, speech,
// lift-off and landing, and the follower's answer to it: first percept, go, decision, lift-off,
// landing, lag and outcome. Built from the trial's typed events (trial_events.h) and the step
// matching that FollowerFigures' counts and lags come from (step_matching.h).

#include <limits>
#include <string>
#include <vector>

#include "duet/experiments/trial.h"

namespace duet::experiments {

/// One robot step and the follower's answer. Times in s of simulated time; NaN: none.
struct StepRecord {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  int step = 0;      ///< plan step, 1-based (events.csv `step`)
  int box_step = 0;  ///< 1..6
  int foot = 0;      ///< stepping foot: 0 left, 1 right
  double cue_onset_t = kNone;     ///< the robot's upper-body cue event (HW, HD, TR)
  double speech_onset_t = kNone;  ///< its sentence (SC, SD)
  double planned_liftoff_t = kNone;  ///< the plan's lift-off: the follower's lag is measured from it
  double liftoff_t = kNone, landing_t = kNone;  ///< measured (ankle F/T contact) for the stepping foot
  bool with_follower = false;
  /// The follower step matched to this one (none: missed, or no follower).
  double first_percept_t = kNone, go_t = kNone, decision_t = kNone;
  double follower_liftoff_t = kNone, follower_landing_t = kNone;
  int follower_box_step = 0;           ///< the step it committed to (0: none)
  double follower_confidence = kNone;  ///< its posterior at commitment
  double lag_s = kNone;                ///< follower_liftoff_t - planned_liftoff_t
  std::string outcome;                 ///< "right", "wrong", "missed"; "" without a follower
};

/// The trial's robot steps that lifted off before its end, in plan order (empty without a
/// schedule). For a trial with a follower, lag_s and outcome are FollowerFigures::lags_s and
/// correct, step for step.
std::vector<StepRecord> calcStepRecords(const TrialResult& r);

/// steps.csv: the header (stepColumnInfo(), columns.h), then one row per record; empty fields
/// where a value is none; numbers with kCsvDigits significant digits.
std::string formatStepsCsv(const std::vector<StepRecord>& steps);

}  // namespace duet::experiments
