#include "duet/experiments/steps.h"

#include <cmath>
#include <map>

#include "duet/experiments/columns.h"
#include "duet/io.h"
#include "step_matching.h"

namespace duet::experiments {

namespace {

using detail::FollowerStep;

/// A follower step as FollowerRecorder builds it (one per decision), with the times steps.csv
/// reports beside the matching's fields.
struct FollowerAnswer {
  FollowerStep step;
  double first_percept_t = StepRecord::kNone, go_t = StepRecord::kNone, landing_t = StepRecord::kNone;
};

/// The follower's steps from its events, in the order FollowerRecorder::record makes them: a
/// decision opens a step, a lift-off sets its lift, a commit its choice and confidence, the first
/// landing after the lift its landing.
std::vector<FollowerAnswer> rebuildFollowerSteps(const std::vector<TrialEvent>& events) {
  std::vector<FollowerAnswer> out;
  for (const TrialEvent& e : events) {
    if (e.actor != Actor::Human) continue;
    if (e.kind == EventKind::Decision) {
      FollowerAnswer a;
      a.step = {e.t, -1, e.foot, -1, 0};
      a.first_percept_t = e.first_percept_t;
      a.go_t = e.go_t;
      out.push_back(a);
    }
    if (out.empty()) continue;
    FollowerAnswer& a = out.back();
    if (e.kind == EventKind::Liftoff) a.step.t_lift = e.t;
    if (e.kind == EventKind::Commit) {
      a.step.pattern_step = e.box_step - 1;
      a.step.confidence = e.confidence;
    }
    if (e.kind == EventKind::Landing && a.step.t_lift >= 0 && std::isnan(a.landing_t)) a.landing_t = e.t;
  }
  return out;
}

/// The robot's measured lift-off of `foot` for plan step `step`, and the same foot's next landing.
void findRobotContact(const std::vector<TrialEvent>& events, int step, int foot, StepRecord& rec) {
  for (const TrialEvent& e : events) {
    if (e.actor != Actor::Robot || e.foot != foot) continue;
    if (std::isnan(rec.liftoff_t) && e.kind == EventKind::Liftoff && e.step == step) rec.liftoff_t = e.t;
    if (!std::isnan(rec.liftoff_t) && e.kind == EventKind::Landing && e.t > rec.liftoff_t) {
      rec.landing_t = e.t;
      return;
    }
  }
}

/// Cue and speech onsets by plan step: the cue event names its step; sentences are spoken in
/// the schedule's order, so the k-th speech event is the k-th cue that has words.
void findOnsets(const TrialResult& r, std::map<int, double>& cue, std::map<int, double>& speech) {
  std::vector<int> spoken;  // plan step (1-based) of each cue with words, in order
  for (const auto& c : r.schedule->cues)
    if (!c.speech.empty()) spoken.push_back(c.step_index + 1);
  std::size_t k = 0;
  for (const TrialEvent& e : r.events) {
    if (e.kind == EventKind::Cue && !cue.count(e.step)) cue[e.step] = e.t;
    if (e.kind == EventKind::Speech && k < spoken.size()) speech[spoken[k++]] = e.t;
  }
}

std::string number(double v) { return std::isfinite(v) ? formatSignificant(v, kCsvDigits) : ""; }
std::string count(int v) { return v > 0 ? std::to_string(v) : ""; }

/// One column of steps.csv: what it is and its text for a record.
struct StepColumn {
  ColumnInfo info;
  std::string (*text)(const StepRecord&);
};

// steps.csv's columns in file order: the one place that names and describes them.
const StepColumn kStepColumns[] = {
    {{"step", "1", "-", "the robot's plan step, from 1 (events.csv step)"},
     [](const StepRecord& s) { return count(s.step); }},
    {{"box_step", "1", "-", "step 1..6 of the box step"}, [](const StepRecord& s) { return count(s.box_step); }},
    {{"foot", "-", "-", "the robot's stepping foot, left or right"},
     [](const StepRecord& s) { return std::string(s.foot == 0 ? "left" : "right"); }},
    {{"cue_onset_t", "s", "-", "the robot's upper-body cue starts (HW, HD, TR; empty without one)"},
     [](const StepRecord& s) { return number(s.cue_onset_t); }},
    {{"speech_onset_t", "s", "-", "the robot's sentence starts (SC, SD; empty without one)"},
     [](const StepRecord& s) { return number(s.speech_onset_t); }},
    {{"planned_liftoff_t", "s", "-", "the plan's lift-off of the step (the follower's lag is from it)"},
     [](const StepRecord& s) { return number(s.planned_liftoff_t); }},
    {{"liftoff_t", "s", "-", "the stepping foot's measured lift-off (ankle F/T below 5 N)"},
     [](const StepRecord& s) { return number(s.liftoff_t); }},
    {{"landing_t", "s", "-", "the stepping foot's next measured landing (ankle F/T above 30 N)"},
     [](const StepRecord& s) { return number(s.landing_t); }},
    {{"follower_first_percept_t", "s", "-", "the answering step's first percept reached the follower"},
     [](const StepRecord& s) { return number(s.first_percept_t); }},
    {{"follower_go_t", "s", "-", "the percept that let the follower start arrived"},
     [](const StepRecord& s) { return number(s.go_t); }},
    {{"follower_decision_t", "s", "-", "the follower chose its step (it starts to move)"},
     [](const StepRecord& s) { return number(s.decision_t); }},
    {{"follower_liftoff_t", "s", "-", "the follower's stepping foot lifted off"},
     [](const StepRecord& s) { return number(s.follower_liftoff_t); }},
    {{"follower_landing_t", "s", "-", "the follower's stepping foot landed"},
     [](const StepRecord& s) { return number(s.follower_landing_t); }},
    {{"follower_box_step", "1", "-", "the box step the follower committed to"},
     [](const StepRecord& s) { return count(s.follower_box_step); }},
    {{"follower_confidence", "1", "-", "the follower's posterior of its step at commitment"},
     [](const StepRecord& s) { return number(s.follower_confidence); }},
    {{"lag_s", "s", "-", "follower_liftoff_t - planned_liftoff_t"}, [](const StepRecord& s) { return number(s.lag_s); }},
    {{"outcome", "-", "-", "right, wrong (another box step) or missed (no answer); empty without a follower"},
     [](const StepRecord& s) { return s.outcome; }},
};

}  // namespace

std::vector<ColumnInfo> stepColumnInfo() {
  std::vector<ColumnInfo> out;
  for (const auto& c : kStepColumns) out.push_back(c.info);
  return out;
}

std::vector<StepRecord> calcStepRecords(const TrialResult& r) {
  std::vector<StepRecord> out;
  if (!r.schedule) return out;
  // The plan the walking controller ran: a safety stop drops the steps not yet started.
  robot::FootstepPlan plan = r.schedule->plan;
  if (r.safety_stop) plan.stopAfter(*r.safety_stop_time_s);
  std::map<int, double> cue_onset_s, cue, speech;  // cue_onset_s by plan index, as trial.cpp passes it
  for (const auto& c : r.schedule->cues) cue_onset_s[c.step_index] = c.cue_onset_s;
  findOnsets(r, cue, speech);
  const std::vector<FollowerAnswer> answers = rebuildFollowerSteps(r.events);
  std::vector<FollowerStep> steps;
  for (const auto& a : answers) steps.push_back(a.step);
  for (const detail::StepMatch& m : detail::matchSteps(steps, plan, r.duration_s, cue_onset_s)) {
    StepRecord rec;
    rec.step = m.robot->index + 1;
    rec.box_step = m.robot->box_step;
    rec.foot = m.robot->foot == robot::Foot::Left ? 0 : 1;
    if (cue.count(rec.step)) rec.cue_onset_t = cue[rec.step];
    if (speech.count(rec.step)) rec.speech_onset_t = speech[rec.step];
    rec.planned_liftoff_t = m.robot->t_liftoff;
    findRobotContact(r.events, rec.step, rec.foot, rec);
    rec.with_follower = r.follower.present;
    if (rec.with_follower) rec.outcome = "missed";
    if (m.follower >= 0) {
      const FollowerAnswer& a = answers[std::size_t(m.follower)];
      rec.first_percept_t = a.first_percept_t;
      rec.go_t = a.go_t;
      rec.decision_t = a.step.t_decision;
      rec.follower_liftoff_t = a.step.t_lift;
      rec.follower_landing_t = a.landing_t;
      rec.follower_box_step = a.step.pattern_step + 1;
      if (a.step.pattern_step >= 0) rec.follower_confidence = a.step.confidence;
      rec.lag_s = a.step.t_lift - m.robot->t_liftoff;
      rec.outcome = a.step.pattern_step == m.robot->box_step - 1 ? "right" : "wrong";
    }
    out.push_back(rec);
  }
  return out;
}

std::string formatStepsCsv(const std::vector<StepRecord>& steps) {
  std::string out;
  for (const auto& c : kStepColumns) out += (out.empty() ? "" : ",") + c.info.name;
  out += "\n";
  for (const StepRecord& s : steps) {
    bool first = true;
    for (const auto& c : kStepColumns) {
      if (!first) out += ',';
      out += c.text(s);
      first = false;
    }
    out += "\n";
  }
  return out;
}

}  // namespace duet::experiments
