#include "step_matching.h"

#include <algorithm>
#include <cmath>

namespace duet::experiments::detail {

namespace {

/// The robot steps that lifted off before t_end, with when each began.
void findBegunRobotSteps(const robot::FootstepPlan& plan, double t_end, const std::map<int, double>& cue_onset_s,
                         std::vector<const robot::PlannedStep*>& steps, std::vector<double>& begun) {
  for (const auto& st : plan.steps())
    if (st.t_liftoff < t_end) {
      steps.push_back(&st);
      const auto cue = cue_onset_s.find(st.index);
      begun.push_back(cue == cue_onset_s.end() ? st.t_start : std::min(st.t_start, cue->second));
    }
}

}  // namespace

std::vector<StepMatch> matchSteps(const std::vector<FollowerStep>& steps, const robot::FootstepPlan& plan,
                                  double t_end, const std::map<int, double>& cue_onset_s, int* lifted, int* unled) {
  std::vector<const robot::PlannedStep*> robot_steps;
  std::vector<double> begun;
  findBegunRobotSteps(plan, t_end, cue_onset_s, robot_steps, begun);
  std::vector<StepMatch> match;
  for (std::size_t i = 0; i < robot_steps.size(); ++i) match.push_back({robot_steps[i], begun[i], -1});
  int n_lifted = 0, n_unled = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].t_lift < 0) continue;  // decided but never lifted (the run ended)
    ++n_lifted;
    int latest = -1;
    for (std::size_t i = 0; i < robot_steps.size(); ++i)
      if (begun[i] <= steps[k].t_decision + 1e-9) latest = int(i);
    if (latest < 0 || match[std::size_t(latest)].follower >= 0) {
      ++n_unled;  // a step nobody led
      continue;
    }
    match[std::size_t(latest)].follower = int(k);
  }
  if (lifted) *lifted = n_lifted;
  if (unled) *unled = n_unled;
  return match;
}

void matchFollowerSteps(const std::vector<FollowerStep>& steps, const robot::FootstepPlan& plan, double t_end,
                        const std::map<int, double>& cue_onset_s, FollowerFigures& f) {
  int lifted = 0, unled = 0;
  const std::vector<StepMatch> match = matchSteps(steps, plan, t_end, cue_onset_s, &lifted, &unled);
  f.steps = lifted;
  f.wrong_steps += unled;
  double lag_sum = 0, conf_sum = 0;
  int matched = 0;
  for (const StepMatch& m : match) {
    if (m.follower < 0) {
      ++f.missed_steps;
      f.lags_s.push_back(std::nan(""));
      f.correct.push_back(0);
      continue;
    }
    const FollowerStep& hs = steps[std::size_t(m.follower)];
    const bool right = hs.pattern_step == m.robot->box_step - 1;
    if (!right) ++f.wrong_steps;
    const double lag = hs.t_lift - m.robot->t_liftoff;
    f.lags_s.push_back(lag);
    f.correct.push_back(right ? 1 : 0);
    lag_sum += lag;
    conf_sum += hs.confidence;
    f.max_abs_lag_s = std::max(f.max_abs_lag_s, std::abs(lag));
    ++matched;
  }
  f.mean_lag_s = matched ? lag_sum / matched : 0;
  f.mean_confidence = matched ? conf_sum / matched : 0;
}

}  // namespace duet::experiments::detail
