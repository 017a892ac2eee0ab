#include "duet/experiments/trial_events.h"

#include <cmath>
#include <stdexcept>

#include "duet/experiments/columns.h"
#include "duet/io.h"

namespace duet::experiments {

const char* toString(Actor a) { return a == Actor::Robot ? "robot" : "human"; }

const char* toString(EventKind k) {
  switch (k) {
    case EventKind::Cue: return "cue";
    case EventKind::Speech: return "speech";
    case EventKind::Liftoff: return "liftoff";
    case EventKind::Landing: return "landing";
    case EventKind::SafetyStop: return "safety_stop";
    case EventKind::Fall: return "fall";
    case EventKind::Decision: return "decision";
    case EventKind::Commit: return "commit";
    case EventKind::Review: return "review";
  }
  return "?";
}

EventKind toEventKind(human::FollowerEventKind k) {
  switch (k) {
    case human::FollowerEventKind::Decision: return EventKind::Decision;
    case human::FollowerEventKind::Commit: return EventKind::Commit;
    case human::FollowerEventKind::Liftoff: return EventKind::Liftoff;
    case human::FollowerEventKind::Landing: return EventKind::Landing;
    case human::FollowerEventKind::Review: return EventKind::Review;
  }
  throw std::logic_error("unknown follower event kind");
}

namespace {

const char* sideName(int side) { return side == 0 ? "left" : "right"; }

std::string number(double v) { return std::isfinite(v) ? formatSignificant(v, kCsvDigits) : ""; }
std::string count(int v) { return v > 0 ? std::to_string(v) : ""; }
std::string side(int v) { return v >= 0 ? sideName(v) : ""; }
bool isChoice(EventKind k) { return k == EventKind::Decision || k == EventKind::Commit; }
bool hasConfidence(EventKind k) { return isChoice(k) || k == EventKind::Review; }

/// One column of events.csv: what it is (columns.json) and its text for an event ("" where it
/// does not apply to the event's kind).
struct EventColumn {
  ColumnInfo info;
  std::string (*text)(const TrialEvent&);
};

// events.csv's columns in file order: the one place that names and describes them.
const EventColumn kEventColumns[] = {
    {{"t", "s", "-", "simulated time of the event"}, [](const TrialEvent& e) { return number(e.t); }},
    {{"actor", "-", "-", "robot or human (the follower)"},
     [](const TrialEvent& e) { return std::string(toString(e.actor)); }},
    {{"kind", "-", "-",
      "cue, speech, liftoff, landing, safety_stop, fall, decision, commit or review"},
     [](const TrialEvent& e) { return std::string(toString(e.kind)); }},
    {{"step", "1", "-", "the robot's plan step, from 1 (robot cue, lift-off, landing)"},
     [](const TrialEvent& e) { return count(e.step); }},
    {{"box_step", "1", "-",
      "step 1..6 of the box step: the cue's; the follower's chosen step (decision, commit, review, landing)"},
     [](const TrialEvent& e) { return count(e.box_step); }},
    {{"foot", "-", "-", "left or right: the foot that lifts off or lands; the follower's stepping foot"},
     [](const TrialEvent& e) { return side(e.foot); }},
    {{"hand", "-", "-", "left or right: the cueing hand (cue), the hand that strayed (safety_stop)"},
     [](const TrialEvent& e) { return side(e.hand); }},
    {{"confidence", "1", "-",
      "the follower's posterior of the chosen step (decision, commit), of the step taken afterwards (review)"},
     [](const TrialEvent& e) { return hasConfidence(e.kind) ? number(e.confidence) : ""; }},
    {{"channel", "-", "-", "the percept channel that triggered the follower's step (decision, commit)"},
     [](const TrialEvent& e) { return isChoice(e.kind) ? std::string(human::toString(e.channel)) : ""; }},
    {{"first_percept_t", "s", "-", "decision: when the step's first percept reached the follower"},
     [](const TrialEvent& e) { return e.kind == EventKind::Decision ? number(e.first_percept_t) : ""; }},
    {{"go_t", "s", "-", "decision: when the percept that let the follower start arrived"},
     [](const TrialEvent& e) { return e.kind == EventKind::Decision ? number(e.go_t) : ""; }},
    {{"waited_s", "s", "-", "decision: t - first_percept_t"},
     [](const TrialEvent& e) { return e.kind == EventKind::Decision ? number(e.t - e.first_percept_t) : ""; }},
    {{"hesitation_s", "s", "-", "decision: t - go_t"},
     [](const TrialEvent& e) { return e.kind == EventKind::Decision ? number(e.t - e.go_t) : ""; }},
    {{"decided_confidence", "1", "-",
      "commit: the committed step's posterior when the follower decided to step (the confidence's r_k)"},
     [](const TrialEvent& e) { return e.kind == EventKind::Commit ? number(e.decided_posterior) : ""; }},
    {{"hand_error_m", "m", "-", "safety_stop: the hand's position error that stopped the robot"},
     [](const TrialEvent& e) { return e.kind == EventKind::SafetyStop ? number(e.hand_error_m) : ""; }},
    {{"text", "-", "-", "speech: the words spoken (quoted when they hold a comma)"},
     [](const TrialEvent& e) { return e.kind == EventKind::Speech ? csvField(e.text) : ""; }},
};

}  // namespace

std::vector<ColumnInfo> eventColumnInfo() {
  std::vector<ColumnInfo> out;
  for (const auto& c : kEventColumns) out.push_back(c.info);
  return out;
}

std::string formatEventsCsv(const std::vector<TrialEvent>& events) {
  std::string out;
  for (const auto& c : kEventColumns) out += (out.empty() ? "" : ",") + c.info.name;
  out += "\n";
  for (const auto& e : events) {
    bool first = true;
    for (const auto& c : kEventColumns) {
      if (!first) out += ',';
      out += c.text(e);
      first = false;
    }
    out += "\n";
  }
  return out;
}

}  // namespace duet::experiments
