// The follower's confidence (docs/metrics.md "confidence"): how well it knew what step to take,
// from its own decision process: per robot step, the posterior the step it took had when it
// decided to step, discounted by its hesitation, 0 for a step it missed. Nothing here knows
// which signals led the trial.
#include <algorithm>
#include <cmath>

#include "metrics_internal.h"

namespace duet::experiments::detail {

namespace {

/// The box step's six alternatives (box_step.md).
constexpr int kPatternSteps = 6;

/// The step a Review is about: the earliest committed, unreviewed step of its box step before
/// it (the follower reviews its steps in order); else the earliest unreviewed one.
FollowerStepRecord* findReviewed(std::vector<FollowerStepRecord>& steps, const TrialEvent& review) {
  FollowerStepRecord* any = nullptr;
  for (auto& s : steps) {
    if (std::isnan(s.commit_posterior) || !std::isnan(s.review_posterior)) continue;
    if (s.commit_box == review.box_step) return &s;
    if (!any) any = &s;
  }
  return any;
}

}  // namespace

std::vector<FollowerStepRecord> findFollowerSteps(const std::vector<TrialEvent>& events) {
  std::vector<FollowerStepRecord> steps;
  for (const auto& e : events) {
    if (e.actor != Actor::Human) continue;
    if (e.kind == EventKind::Decision) {
      FollowerStepRecord s;
      s.t_decision = e.t;
      s.first_percept_t = e.first_percept_t;
      s.go_t = e.go_t;
      s.decision_box = e.box_step;
      s.decision_posterior = e.confidence;
      steps.push_back(s);
    } else if (steps.empty()) {
      continue;
    } else if (e.kind == EventKind::Commit && std::isnan(steps.back().commit_posterior)) {
      steps.back().commit_box = e.box_step;
      steps.back().commit_posterior = e.confidence;
      steps.back().decided_posterior = e.decided_posterior;
    } else if (e.kind == EventKind::Liftoff && std::isnan(steps.back().t_lift)) {
      steps.back().t_lift = e.t;
    } else if (e.kind == EventKind::Review) {
      if (FollowerStepRecord* s = findReviewed(steps, e)) s->review_posterior = e.confidence;
    }
  }
  return steps;
}

std::vector<int> matchToRobot(const std::vector<FollowerStepRecord>& steps, const std::vector<RobotStep>& robot) {
  std::vector<int> match(robot.size(), -1);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (std::isnan(steps[k].t_lift)) continue;  // decided but never lifted (the run ended)
    int latest = -1;
    for (std::size_t i = 0; i < robot.size(); ++i)
      if (robot[i].begun <= steps[k].t_decision + 1e-9) latest = int(i);
    if (latest >= 0 && match[std::size_t(latest)] < 0) match[std::size_t(latest)] = int(k);
  }
  return match;
}

ConfidenceTerms calcConfidenceTerms(const MetricsInput& in, std::optional<double>& confidence) {
  ConfidenceTerms c;
  const auto steps = findFollowerSteps(in.r.events);
  const auto match = matchToRobot(steps, in.robot_steps);
  const double rt = calcChoiceReactionTime(kPatternSteps);
  const auto& lags = in.r.follower.lags_s;
  const bool lags_apply = lags.size() == in.robot_steps.size();
  c.steps = int(in.robot_steps.size());
  c.wrong_steps = in.r.follower.wrong_steps;
  double sum = 0, decided = 0, commit = 0, review = 0, hesitation = 0, discount = 0, wait = 0;
  int answered = 0, committed = 0, waited = 0;
  for (std::size_t k = 0; k < in.robot_steps.size(); ++k) {
    // Missed: the follower did not know what step to take in time (step_matching.cpp's lags).
    if (match[k] < 0 || (lags_apply && std::isnan(lags[k]))) {
      ++c.missed_steps;
      continue;
    }
    const FollowerStepRecord& s = steps[std::size_t(match[k])];
    // Deliberation runs from the percept that let the follower start (go_t); before it, it
    // waited for the leader's timing (a torso turn tells where, not when), which is no doubt
    // about the step (Kiani et al. 2014's effect is deliberation time). Records without go_t
    // (hand-built, older) count from the first percept.
    const double from = std::isnan(s.go_t) ? s.first_percept_t : s.go_t;
    const double tau = std::isnan(from) ? 0.0 : std::max(0.0, s.t_decision - from);
    if (!std::isnan(s.first_percept_t)) wait += std::max(0.0, s.t_decision - s.first_percept_t), ++waited;
    const double h = std::exp(-tau / rt);
    // What it knew when it took the step (Kiani & Shadlen 2009: certainty read out with the
    // choice); the step it took is the committed one, whose belief at the decision is
    // Commit's decided_posterior (records without it: the decision's own posterior).
    const double r = !std::isnan(s.decided_posterior) ? s.decided_posterior
                     : !std::isnan(s.decision_posterior) ? s.decision_posterior : 0.0;
    decided += r;
    if (!std::isnan(s.review_posterior)) review += s.review_posterior, ++c.reviewed_steps;
    if (!std::isnan(s.commit_posterior)) commit += s.commit_posterior, ++committed;
    if (s.commit_box > 0 && s.commit_box != s.decision_box) ++c.corrected_steps;
    hesitation += tau, discount += h, ++answered;
    sum += r * h;
  }
  if (answered) c.mean_decided_posterior = decided / answered;
  if (committed) c.mean_commit_posterior = commit / committed;
  if (c.reviewed_steps) c.mean_review_posterior = review / c.reviewed_steps;
  if (answered) c.mean_hesitation_s = hesitation / answered, c.mean_hesitation_discount = discount / answered;
  if (waited) c.mean_wait_s = wait / waited;
  if (c.steps) confidence = sum / c.steps;
  return c;
}

}  // namespace duet::experiments::detail
