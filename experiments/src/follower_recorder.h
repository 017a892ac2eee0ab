#pragma once
// The follower's side of a trial: its events, the hand contact forces and their work on it, its
// arm effort, its fall, the feet distance; at the end, its steps matched to the robot's.

#include <map>
#include <vector>

#include "duet/experiments/trial.h"
#include "robot_recorder.h"
#include "step_matching.h"
#include "trial_geometry.h"

namespace duet::experiments::detail {

class FollowerRecorder {
 public:
  FollowerRecorder(coupling::CoSimulation& sim, const TrialParams& p, TrialResult& r);

  /// Once per control tick, after the robot's recorder (whose sample this one completes when
  /// `sample`). @return whether the follower fell in this tick.
  bool tick(double dt, bool sample);

  /// The run's end: records the follower's last events (HumanPartner::finish), then its
  /// figures and its steps matched to the robot's. cue_onset_s: per plan step index, its cue onset (absent: the step's t_start).
  void finish(const robot::FootstepPlan& plan, double t_end, const std::map<int, double>& cue_onset_s);

 private:
  void record(const human::FollowerEvent& e);
  FollowerSample calcSample(const coupling::HumanPartner& h, const SimTK::State& s,
                            const std::array<coupling::HandContact::Reading, 2>& hands, double effort);
  /// The four lowest corners of contact box `box`: its sole, world x-y.
  std::vector<Point> findSoleQuad(int box, const SimTK::State& s) const;

  coupling::CoSimulation& sim_;
  const TrialParams& p_;
  TrialResult& r_;
  HandForceMeter meter_;
  std::vector<std::size_t> effort_joints_;  ///< shoulder and elbow flexion joints
  std::vector<FollowerStep> steps_;
  double effort_sum_sq_ = 0, z0_ = 0;
  long ticks_ = 0;
};

}  // namespace duet::experiments::detail
