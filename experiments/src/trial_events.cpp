#include "duet/experiments/trial_events.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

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

std::string formatRobotDetail(const TrialEvent& e, const std::string& signals) {
  switch (e.kind) {
    case EventKind::Liftoff:
    case EventKind::Landing:
      return "foot=" + std::string(sideName(e.foot)) + (e.step > 0 ? " step=" + std::to_string(e.step) : "");
    case EventKind::Cue:
      return "step=" + std::to_string(e.step) + " box_step=" + std::to_string(e.box_step) +
             " hand=" + sideName(e.hand) + " signals=" + signals;
    case EventKind::Speech: return e.text;
    case EventKind::SafetyStop:
      return std::string(sideName(e.hand)) + " hand " + std::to_string(e.hand_error_m) + " m from its target";
    case EventKind::Fall: return "trunk tilt or base height beyond limits";
    default: return "";
  }
}

std::string formatHumanDetail(const TrialEvent& e) {
  if (e.kind == EventKind::Fall) return "trunk tilt or pelvis height beyond limits";
  std::ostringstream detail;
  detail << "foot=" << sideName(e.foot);
  if (e.kind == EventKind::Landing && e.box_step > 0) detail << " box_step=" << e.box_step;
  if (e.kind == EventKind::Decision || e.kind == EventKind::Commit || e.kind == EventKind::Review)
    detail << " box_step=" << e.box_step << " confidence=" << std::setprecision(3) << e.confidence;
  if (e.kind == EventKind::Decision || e.kind == EventKind::Commit) detail << " channel=" << human::toString(e.channel);
  if (e.kind == EventKind::Decision && std::isfinite(e.first_percept_t))
    detail << " waited_s=" << std::setprecision(3) << e.t - e.first_percept_t;
  if (e.kind == EventKind::Decision && std::isfinite(e.go_t))
    detail << " hesitation_s=" << std::setprecision(3) << e.t - e.go_t;
  if (e.kind == EventKind::Commit && std::isfinite(e.decided_posterior))
    detail << " decided_confidence=" << std::setprecision(3) << e.decided_posterior;
  return detail.str();
}

}  // namespace

std::string formatEventDetail(const TrialEvent& e, const std::string& signals) {
  return e.actor == Actor::Robot ? formatRobotDetail(e, signals) : formatHumanDetail(e);
}

std::string formatEventsCsv(const std::vector<TrialEvent>& events, const std::string& signals) {
  std::string out = "t,actor,kind,detail\n";
  for (const auto& e : events)
    out += formatSignificant(e.t, kCsvDigits) + "," + toString(e.actor) + "," + toString(e.kind) + "," +
           csvField(formatEventDetail(e, signals)) + "\n";
  return out;
}

}  // namespace duet::experiments
