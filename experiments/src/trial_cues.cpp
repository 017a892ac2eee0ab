#include "trial_cues.h"

#include <algorithm>

#include "duet/robot/open_posture.h"

namespace duet::experiments::detail {

TrialCues::TrialCues(coupling::CoSimulation& sim, robot::WalkingController& wc, const TrialParams& p,
                     std::vector<robot::StepCue> cues, TrialResult& r)
    : sim_(sim), wc_(wc), p_(p), cues_(std::move(cues)), r_(r) {
  sim.system().realize(sim.getState(), SimTK::Stage::Velocity);
  task_ = std::make_unique<robot::UpperBodyTask>(sim.robot(), p.controller, sim.getState(),
                                                   sim.params().control_period_s);
  rest_ = task_->getTargets();
  rest_q_ = sim.robot().commands();
  torso_yaw_ = std::size_t(sim.robot().jointIndex(robot::ReemcNames::torso_yaw_joint));
}

void TrialCues::tick(const robot::RobotSensors& sensors, std::vector<double>& q_c, std::vector<double>& qdot_c) {
  const double t = sensors.t;
  const int now = stopped_ ? -1 : findActiveCue(t);
  if (now != current_) switchCue(now);
  announce(t);
  task_->update(sim_.getState(), sensors, q_c, qdot_c);
  for (int side = 0; side < 2; ++side) {
    const double err = task_->positionErrors()[side];
    r_.max_hand_error_m = std::max(r_.max_hand_error_m, err);
    if (!stopped_ && err > p_.safety_deflection_m) stop(t, side, err);
  }
}

int TrialCues::findActiveCue(double t) const {
  for (std::size_t i = 0; i < cues_.size(); ++i)
    if (t >= cues_[i].cue_onset_s && t < cues_[i].cue_end_s) return int(i);
  return -1;
}

void TrialCues::switchCue(int cue) {
  current_ = cue;
  robot::UpperBodyTargets targets = rest_;
  std::vector<double> q_start = rest_q_;
  if (cue >= 0) {
    const robot::StepCue& c = cues_[std::size_t(cue)];
    const int hand = c.foot == robot::Foot::Left ? 0 : 1;
    targets.X_d[hand].translation() += c.hand_offset_m;
    targets.F_app[hand] = c.F_app;
    q_start[torso_yaw_] = c.torso_yaw_rad;
    if (c.hand_offset_m.norm() > 0 || c.torso_yaw_rad != 0)
      q_start = robot::solveArms(sim_.robot(), targets.X_d, q_start).q;
  }
  targets.q_d = robot::gatherUpperBody(q_start);
  task_->updTargets() = targets;
}

void TrialCues::announce(double t) {
  while (next_event_ < cues_.size() && t >= cues_[next_event_].cue_onset_s) {
    const robot::StepCue& c = cues_[next_event_++];
    if (p_.leading->signals.hasUpperBodyCue()) {
      TrialEvent e = makeEvent(t, Actor::Robot, EventKind::Cue);
      e.step = c.step_index + 1;
      e.box_step = c.box_step;
      e.hand = c.foot == robot::Foot::Left ? 0 : 1;
      r_.events.push_back(e);
    }
    if (!c.speech.empty()) pending_speech_.push_back(c);
  }
  while (!pending_speech_.empty() && t >= pending_speech_.front().speech_start_s) {
    announceSpeech(pending_speech_.front(), t);
    pending_speech_.erase(pending_speech_.begin());
  }
}

void TrialCues::announceSpeech(const robot::StepCue& c, double t) {
  TrialEvent e = makeEvent(t, Actor::Robot, EventKind::Speech);
  e.text = c.speech;
  r_.events.push_back(e);
  coupling::HumanPartner* h = sim_.updPartner();
  if (!h) return;
  // The words only: what they mean is the follower's to understand (human/speech.h).
  h->hear({c.speech_start_s, c.speech_end_s - c.speech_start_s, c.speech});
}

void TrialCues::stop(double t, int side, double err) {
  stopped_ = true;
  r_.safety_stop = true;
  r_.safety_stop_time_s = t;
  r_.safety_stop_hand_error_m = err;
  TrialEvent e = makeEvent(t, Actor::Robot, EventKind::SafetyStop);
  e.hand = side;
  e.hand_error_m = err;
  r_.events.push_back(e);
  wc_.stopAfter(t);
  switchCue(-1);
  cues_.clear();
  pending_speech_.clear();
}

}  // namespace duet::experiments::detail
