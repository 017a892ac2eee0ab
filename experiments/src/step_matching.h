#pragma once
// The follower's steps against the robot's (FollowerFigures' steps, wrong, missed, lags).

#include <map>
#include <vector>

#include "duet/experiments/trial.h"

namespace duet::experiments::detail {

/// One follower step: when it decided, lifted off (-1: never) and what it chose.
struct FollowerStep {
  double t_decision = 0, t_lift = -1;
  int foot = -1, pattern_step = -1;  ///< pattern_step 0-based, -1 until committed
  double confidence = 0;             ///< at commitment
};

/// A robot step that lifted off before t_end, when it began, and the follower step (index into
/// the follower's steps) that answered it, or -1 (missed).
struct StepMatch {
  const robot::PlannedStep* robot = nullptr;
  double begun = 0;  ///< s: its cue onset, or its cycle's t_start without one (the earlier)
  int follower = -1;
};

/// The matching of matchFollowerSteps: per robot step that lifted off before t_end, in plan
/// order, the follower step that answered it. `lifted`: the follower steps that lifted off;
/// `unled`: those that answered no step (before any, or a second answer).
std::vector<StepMatch> matchSteps(const std::vector<FollowerStep>& steps, const robot::FootstepPlan& plan,
                                  double t_end, const std::map<int, double>& cue_onset_s, int* lifted = nullptr,
                                  int* unled = nullptr);

/// Matches follower steps to robot steps and fills f's step counts, lags and confidence. A
/// follower step answers the latest robot step that had begun when the follower decided (its
/// cue onset from `cue_onset_s` by plan step index, or its cycle's t_start without one); a
/// second answer to the same step, or one before any, is a wrong step. Robot steps count when
/// they lifted off before t_end.
void matchFollowerSteps(const std::vector<FollowerStep>& steps, const robot::FootstepPlan& plan, double t_end,
                        const std::map<int, double>& cue_onset_s, FollowerFigures& f);

}  // namespace duet::experiments::detail
