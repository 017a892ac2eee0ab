#pragma once
// What happened in a trial, as typed records (docs/outputs.md "events.csv"): who, what, when,
// and the step, foot and hand it concerns. events.csv writes one column per field, empty where
// the field does not apply to the kind.

#include <limits>
#include <string>
#include <vector>

#include "duet/human/follower.h"

namespace duet::experiments {

enum class Actor { Robot, Human };

enum class EventKind {
  Cue,         ///< robot: an upper-body cue (HW, HD, TR) starts
  Speech,      ///< robot: a sentence starts (SC, SD)
  Liftoff,     ///< a foot leaves the ground
  Landing,     ///< a foot touches down
  SafetyStop,  ///< robot: a hand strayed beyond safety.deflection_m
  Fall,        ///< trunk tilt or pelvis/base height beyond the trial's limits
  Decision,    ///< human: the follower chose a step (it starts to move)
  Commit,      ///< human: the follower committed to the step it chose
  Review,      ///< human: its belief in a step it took, once that step's evidence was in
};

/// One event. Fields that do not apply to a kind keep their "none" value.
struct TrialEvent {
  double t = 0;  ///< simulated time, s
  Actor actor = Actor::Robot;
  EventKind kind = EventKind::Liftoff;
  int step = 0;      ///< the robot's plan step, 1-based (robot lift-off, landing, cue); 0: none
  int box_step = 0;  ///< the box step's step 1..6 (cue; the follower's choice); 0: none
  int foot = -1;     ///< 0 left, 1 right (lift-off, landing, every follower event); -1: none
  int hand = -1;     ///< 0 left, 1 right (cue: the cueing hand; safety stop: the hand); -1: none
  /// Decision, Commit: the posterior of the chosen step; Review: of the step taken, afterwards.
  double confidence = 0;
  /// Decision: when the step's first percept reached the follower's decision, s (NaN: none).
  double first_percept_t = std::numeric_limits<double>::quiet_NaN();
  /// Decision: when the percept that let it start arrived, s (human::FollowerEvent::go_t).
  double go_t = std::numeric_limits<double>::quiet_NaN();
  /// Commit: the posterior the committed step had at the Decision (human::FollowerEvent).
  double decided_posterior = std::numeric_limits<double>::quiet_NaN();
  /// Decision, Commit: the channel whose percept triggered the step.
  human::PerceptChannel channel = human::PerceptChannel::None;
  std::string text;       ///< Speech: the words spoken
  double hand_error_m = 0;  ///< SafetyStop: the hand's position error that stopped the trial
};

/// An event at t (s) of `actor`, of `kind`, every other field "none".
inline TrialEvent makeEvent(double t, Actor actor, EventKind kind) {
  TrialEvent e;
  e.t = t;
  e.actor = actor;
  e.kind = kind;
  return e;
}

const char* toString(Actor a);
const char* toString(EventKind k);
/// The trial's event kind of a follower's event.
EventKind toEventKind(human::FollowerEventKind k);

/// events.csv: one row per event in time order, one column per field (eventColumnInfo(), columns.h),
/// empty where the field does not apply; numbers with kCsvDigits significant digits.
std::string formatEventsCsv(const std::vector<TrialEvent>& events);

}  // namespace duet::experiments
