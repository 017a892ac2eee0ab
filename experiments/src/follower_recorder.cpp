#include "follower_recorder.h"

#include <algorithm>
#include <cmath>

namespace duet::experiments::detail {

using SimTK::Vec3;

FollowerRecorder::FollowerRecorder(coupling::CoSimulation& sim, const TrialParams& p, TrialResult& r)
    : sim_(sim), p_(p), r_(r) {
  const auto& s = sim.getState();
  sim.system().realize(s, SimTK::Stage::Position);
  z0_ = sim.partner()->findSegmentTransform(s, "pelvis").p()[2];
  const auto& names = sim.partner()->follower().jointNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].find("shoulder") != std::string::npos || names[i].find("elbow_flexion") != std::string::npos)
      effort_joints_.push_back(i);
  r_.follower.present = true;
  r_.follower.start_distance_m = sim.partner()->startDistance();
  r_.follower.min_feet_distance_m = SimTK::Infinity;
}

bool FollowerRecorder::tick(double dt, bool sample) {
  coupling::HumanPartner& h = *sim_.updPartner();
  const SimTK::State& s = sim_.getState();
  const double t = s.getTime();
  const auto hands = h.calcHandReadings(s);
  std::array<double, 2> f{};
  for (int i = 0; i < 2; ++i) {
    const auto& hr = hands[std::size_t(i)];
    f[std::size_t(i)] = hr.f_on_human_G.norm();
    r_.follower.work_on_human_J += dt * (~hr.f_on_human_G * hr.v_human_G);
  }
  meter_.tick(f, dt);
  double effort_sq = 0;
  for (std::size_t j : effort_joints_) {
    const double e = h.jointTorques()[j] - h.gravityTorques()[j];
    effort_sq += e * e;
  }
  effort_sum_sq_ += effort_sq;
  ++ticks_;
  for (const human::FollowerEvent& e : h.takeEvents()) record(e);
  const SimTK::Transform X_WP = h.findSegmentTransform(s, "pelvis");
  const bool fell = calcTrunkTilt(X_WP.R()) > p_.human_fall_tilt_rad || X_WP.p()[2] < p_.human_fall_height_ratio * z0_;
  if (fell && !r_.follower.fell) {
    r_.follower.fell = true;
    r_.follower.fall_time_s = t;
    TrialEvent e = makeEvent(t, Actor::Human, EventKind::Fall);
    r_.events.push_back(e);
  }
  if (sample && !r_.samples.empty()) r_.samples.back().follower = calcSample(h, s, hands, std::sqrt(effort_sq));
  return fell;
}

void FollowerRecorder::finish(const robot::FootstepPlan& plan, double t_end, const std::map<int, double>& cue_onset_s) {
  // The follower's last events (the review of its last step) before its steps are matched.
  for (const human::FollowerEvent& e : sim_.updPartner()->finish(t_end)) record(e);
  FollowerFigures& f = r_.follower;
  f.hand = meter_.calcFigures();
  f.rms_arm_effort_Nm = ticks_ ? std::sqrt(effort_sum_sq_ / double(ticks_)) : 0;
  if (!std::isfinite(f.min_feet_distance_m)) f.min_feet_distance_m = 0;
  matchFollowerSteps(steps_, plan, t_end, cue_onset_s, f);
}

void FollowerRecorder::record(const human::FollowerEvent& fe) {
  TrialEvent e = makeEvent(fe.t, Actor::Human, toEventKind(fe.kind));
  e.foot = fe.foot == 0 ? 0 : 1;
  if (e.kind == EventKind::Decision) steps_.push_back({fe.t, -1, fe.foot, -1, 0});
  if (e.kind == EventKind::Liftoff && !steps_.empty()) steps_.back().t_lift = fe.t;
  if (e.kind == EventKind::Landing && !steps_.empty() && steps_.back().pattern_step >= 0)
    e.box_step = steps_.back().pattern_step + 1;
  if (e.kind == EventKind::Decision || e.kind == EventKind::Commit) {
    e.box_step = fe.step + 1;
    e.confidence = fe.confidence;
    e.channel = fe.channel;
    e.first_percept_t = fe.first_percept_t;
    e.go_t = fe.go_t;
    e.decided_posterior = fe.decided_posterior;
    if (e.kind == EventKind::Commit && !steps_.empty()) {
      steps_.back().pattern_step = fe.step;
      steps_.back().confidence = fe.confidence;
    }
  }
  if (e.kind == EventKind::Review) {
    e.box_step = fe.step + 1;
    e.confidence = fe.confidence;
  }
  r_.events.push_back(e);
}

FollowerSample FollowerRecorder::calcSample(const coupling::HumanPartner& h, const SimTK::State& s,
                                            const std::array<coupling::HandContact::Reading, 2>& hands,
                                            double effort) {
  FollowerSample row;
  const Vec3 com = h.calcCom(s);
  row.com = SimTK::Vec2(com[0], com[1]);
  row.pelvis_z = h.findSegmentTransform(s, "pelvis").p()[2];
  for (int side = 0; side < 2; ++side) {
    row.hand_G[side] = hands[std::size_t(side)].point_G;
    row.hand_force_G[side] = hands[std::size_t(side)].f_on_human_G;
  }
  double d = SimTK::Infinity;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      d = std::min(d, calcQuadDistance(findSoleQuad(h.soleBox(a), s), findSoleQuad(sim_.soleBox(b), s)));
  r_.follower.min_feet_distance_m = std::min(r_.follower.min_feet_distance_m, d);
  const auto& b = h.follower().lastBalance();
  row.arm_effort_Nm = effort;
  row.feet_distance_m = d;
  row.com_ref = SimTK::Vec2(b.com.x(), b.com.y());
  row.zmp = SimTK::Vec2(b.zmp.x(), b.zmp.y());
  row.dcm = SimTK::Vec2(b.dcm.x(), b.dcm.y());
  row.dcm_ref = SimTK::Vec2(b.dcm_ref.x(), b.dcm_ref.y());
  return row;
}

std::vector<Point> FollowerRecorder::findSoleQuad(int box, const SimTK::State& s) const {
  const auto corners = sim_.ground().findBoxCornersInGround(s, box);
  std::vector<Vec3> sorted(corners.begin(), corners.end());
  std::sort(sorted.begin(), sorted.end(), [](const Vec3& x, const Vec3& y) { return x[2] < y[2]; });
  std::vector<Point> pts;
  for (int i = 0; i < 4; ++i) pts.emplace_back(sorted[std::size_t(i)][0], sorted[std::size_t(i)][1]);
  return pts;
}

}  // namespace duet::experiments::detail
