#include "duet/human/follower.h"

#include <cmath>
#include <limits>

#include "duet/input_error.h"
#include "low_pass.h"

namespace duet::human {

std::vector<std::string> revoluteJoints(const HumanBody& body) {
  std::vector<std::string> names;
  for (const HumanJoint& j : body.joints())
    if (j.type == JointType::Revolute) names.push_back(j.name);
  return names;
}

bool isLegJoint(const std::string& name) {
  return name.find("_hip_") != std::string::npos || name.find("_knee_") != std::string::npos ||
         name.find("_ankle_") != std::string::npos;
}

Eigen::Matrix3d calcPelvisOrientationCommand(double yaw, const Eigen::Matrix3d& R_W_pelvis, double tilt_gain) {
  const Eigen::AngleAxisd tilt(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), R_W_pelvis.col(2)));
  return Eigen::AngleAxisd(-tilt_gain * tilt.angle(), tilt.axis()).toRotationMatrix() *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

namespace {

SoleShape soleOf(const HumanBody& body) {
  const BodySegment& foot = body.segment("left_foot");
  SoleShape s;
  s.center = foot.visual_center_S.head<2>();
  s.size = foot.visual_size.head<2>();
  s.ankle_height_m = foot.visual_size.z();
  return s;
}

double yawOf(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d x = X.linear().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace

Follower::Follower(const HumanBody& body, FollowerParams p, std::vector<PatternStep> pattern,
                   unsigned seed, const Eigen::VectorXd& q_rest, std::array<FootPose, 2> feet,
                   const Eigen::Vector3d& com, const Eigen::Isometry3d& X_W_pelvis)
    : p_(p),
      names_(revoluteJoints(body)),
      pattern_(pattern),
      perception_(p.perception, std::move(pattern), seed),
      decision_(p.perception, int(pattern_.size())),
      review_(decision_),
      decided_(decision_),
      balance_([&] {
        BalanceParams b = p.balance;
        b.com_height_m = com.z();
        b.mass_kg = body.totalMass();
        return b;
      }(), soleOf(body), feet, com.head<2>()),
      legs_{JointChain::between(body, "pelvis", "left_foot"), JointChain::between(body, "pelvis", "right_foot")},
      q_rest_(q_rest),
      q_c_(q_rest) {
  if (q_rest.size() != int(names_.size()))
    throw InputError("follower: rest posture has " + std::to_string(q_rest.size()) + " joints, not " +
                     std::to_string(names_.size()));
  for (int side = 0; side < 2; ++side)
    for (const std::string& n : legs_[side].jointNames())
      for (std::size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == n) leg_index_[side].push_back(int(i));
  pelvis_height_ = X_W_pelvis.translation().z();
  pelvis_yaw_ = yawOf(X_W_pelvis);
  perception_.setHeading(pelvis_yaw_);  // spoken directions are the follower's own
  pelvis_offset_ = X_W_pelvis.translation().head<2>() - com.head<2>();
  decision_.reset(expected_, familiarity());
}

double Follower::familiarity() const {
  return Decision::familiarity(p_.perception, p_.prior_exposure_steps + steps_);
}

FootPose Follower::stepTarget(int h) const {
  const PatternStep& s = pattern_[std::size_t(h)];
  const FootPose& from = balance_.feet()[std::size_t(s.foot)];
  const FootPose& other = balance_.feet()[std::size_t(1 - s.foot)];
  FootPose to = from;
  to.p += s.displacement;
  Eigen::Vector2d capture = p_.capture_gain * (last_balance_.dcm - last_balance_.dcm_ref);
  if (capture.norm() > p_.capture_limit_m) capture *= p_.capture_limit_m / capture.norm();
  to.p += capture;
  // Never cross the feet, never straddle beyond reach: in the other foot's frame, keep the
  // ankle min..max_foot_spacing_m to the side and within max_stride_m ahead or behind.
  const Eigen::Vector2d fwd(std::cos(other.yaw), std::sin(other.yaw)), left_dir(-fwd.y(), fwd.x());
  const double lateral = (to.p - other.p).dot(left_dir), ahead = (to.p - other.p).dot(fwd);
  const double side = s.foot == 0 ? 1.0 : -1.0;
  const double want_lateral = side * std::clamp(side * lateral, p_.min_foot_spacing_m, p_.max_foot_spacing_m);
  const double want_ahead = std::clamp(ahead, -p_.max_stride_m, p_.max_stride_m);
  to.p += (want_lateral - lateral) * left_dir + (want_ahead - ahead) * fwd;
  return to;
}

bool Follower::isAnswered(const Percept& pc, bool& reviewable) {
  // A percept is evidence for the robot step under way when it happened: the one after the
  // robot landings seen by then.
  reviewable = false;
  if (perception_.seesRobotLandings()) {
    const int robot_step = perception_.countRobotLandings(pc.t_episode) + 1;
    reviewable = robot_step == steps_;
    return robot_step <= steps_;
  }
  if (pc.channel == PerceptChannel::Sway || pc.channel == PerceptChannel::Torso || pc.channel == PerceptChannel::Audio) {
    // Without sight of the feet: each robot step shows one weight shift, one torso turn and
    // one sentence; the k-th episode belongs to the k-th step (counted on arrival), and an
    // episode's later levels to its step.
    // (Keyed by the episode: its levels may arrive in any order, each with its own delay.)
    const auto key = std::make_pair(pc.channel, pc.t_episode);
    auto at = episode_step_.find(key);
    if (at == episode_step_.end()) at = episode_step_.emplace(key, ++per_step_seen_[pc.channel]).first;
    const int robot_step = at->second;
    reviewable = robot_step == steps_;
    return robot_step <= steps_;
  }
  reviewable = pc.t_episode < window_start_;  // felt before this step's window: the committed step's
  return reviewable;
}

void Follower::decide(const FollowerInput& in, FollowerOutput& out) {
  const double t = in.t;
  for (const Percept& pc : perception_.takePercepts(t)) {
    bool reviewable = false;
    if (isAnswered(pc, reviewable)) {
      if (reviewable && review_step_ >= 0) review_.add(pc);
      continue;
    }
    decision_.add(pc);
    if (std::isnan(first_percept_t_)) first_percept_t_ = pc.t;
    // A torso turn shows where the leader will step, not when: it precedes the step by the
    // cue time (and the speech), so the follower waits for the leader's weight shift, foot,
    // hand cue or spoken count to step with it. A hand cue starts the step unless the leader
    // has been speaking before its steps: then the speech and the step are still to come.
    const bool haptic = isHaptic(pc.channel);
    if (!go_ && pc.channel != PerceptChannel::Torso && !(haptic && heard_speech_)) {
      go_ = true;
      go_percept_t_ = pc.t;
      go_tick_t_ = t;
      go_channel_ = pc.channel;
    }
  }
  if (go_ && !stepping_ && balance_.isStanding(t) && evidenceReachesBound(t)) {
    // It steps with the leader, on the foot the evidence favours and that foot's best step;
    // the choice stays open until lift-off (reconsiderFoot), the target until retarget_until.
    step_foot_ = decision_.bestFoot(pattern_);
    const int h = decision_.bestForFoot(pattern_, step_foot_);
    balance_.startStep(step_foot_, stepTarget(h), t);
    stepping_ = true;
    decided_ = decision_;
    out.events.push_back(
        {t, FollowerEventKind::Decision, h, step_foot_, decision_.confidence(), go_channel_, first_percept_t_, go_percept_t_});
  }
  if (stepping_) {
    reconsiderFoot(t);
    const int h = decision_.bestForFoot(pattern_, step_foot_);
    if (!balance_.retarget(stepTarget(h), t)) {
      // The landing point is fixed now: this step is decided; the next one's evidence starts.
      FollowerEvent commit{t, FollowerEventKind::Commit, h, step_foot_, decision_.posterior(h), go_channel_};
      commit.decided_posterior = decided_.posterior(h);
      out.events.push_back(commit);
      startReview(t, h, out);
      expected_ = h + 1;
      ++steps_;
      window_start_ = t;
      decision_.reset(expected_, familiarity());
      first_percept_t_ = std::numeric_limits<double>::quiet_NaN();
      go_ = stepping_ = false;
    }
  }
}

void Follower::startReview(double t, int h, FollowerOutput& out) {
  if (review_step_ >= 0) out.events.push_back(review(t));
  review_ = decision_;
  review_step_ = h;
}

FollowerEvent Follower::review(double t) {
  FollowerEvent e{t, FollowerEventKind::Review, review_step_, pattern_[std::size_t(review_step_)].foot,
                  review_.posterior(review_step_), PerceptChannel::None};
  review_step_ = -1;
  return e;
}

std::vector<FollowerEvent> Follower::finish(double t) {
  std::vector<FollowerEvent> events;
  if (review_step_ >= 0) events.push_back(review(t));
  return events;
}

double calcDecisionBound(double waited_s, double slack_s) {
  if (!(slack_s > 0) || waited_s >= slack_s) return 0.5;
  return 1.0 - 0.5 * std::max(0.0, waited_s) / slack_s;
}

bool Follower::evidenceReachesBound(double t) const {
  if (!p_.deliberate) return true;
  // The landings it has seen by go: their stimuli one visual delay before.
  const double seen = perception_.calcRobotStepPeriod(go_tick_t_ - p_.perception.feet.delay_s);
  const double slack = (std::isnan(seen) ? p_.expected_step_period_s : seen) - balance_.stepDuration();
  const double waited = t - go_tick_t_;
  if (!(slack > 0) || waited >= slack) return true;  // at chance: whatever the sums' round-off
  return decision_.footPosterior(pattern_, decision_.bestFoot(pattern_)) >= calcDecisionBound(waited, slack);
}

void Follower::reconsiderFoot(double t) {
  if (balance_.hasLifted()) return;
  const int foot = decision_.bestFoot(pattern_);
  if (foot == step_foot_) return;
  const int h = decision_.bestForFoot(pattern_, foot);
  if (!balance_.changeStep(foot, stepTarget(h), t)) return;
  step_foot_ = foot;
  decided_ = decision_;  // the belief it now steps with
}

FollowerOutput Follower::update(const FollowerInput& in, double dt) {
  FollowerOutput out;
  perception_.setFamiliarity(familiarity());
  perception_.setSelfMotion(!balance_.isStanding(in.t));
  WorldCues cues = in.cues;
  cues.t = in.t;
  for (int i = 0; i < 2; ++i) cues.hand_force[i] = in.hand_force[i].head<2>();
  perception_.observe(cues);
  decide(in, out);

  const Eigen::Vector2d f_hands = (in.hand_force[0] + in.hand_force[1]).head<2>();
  const Eigen::Vector2d com = in.com.head<2>();
  const Eigen::Vector2d com_vel = have_com_prev_ ? Eigen::Vector2d((com - com_prev_) / dt) : Eigen::Vector2d::Zero();
  com_prev_ = com;
  have_com_prev_ = true;
  out.balance = balance_.update(in.t, dt, f_hands, &com, &com_vel);
  if (out.balance.liftoff) out.events.push_back({in.t, FollowerEventKind::Liftoff, -1, out.balance.foot, 0, PerceptChannel::None});
  if (out.balance.landing) out.events.push_back({in.t, FollowerEventKind::Landing, -1, out.balance.foot, 0, PerceptChannel::None});

  // Pelvis where the COM reference needs it (the measured pelvis-COM offset, smoothed).
  const double a = calcLowPassWeight(dt, p_.pelvis_offset_tau_s);
  pelvis_offset_ += a * ((in.X_W_pelvis.translation() - in.com).head<2>() - pelvis_offset_);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() << out.balance.com + pelvis_offset_, pelvis_height_;
  X_WP.linear() = calcPelvisOrientationCommand(pelvis_yaw_, in.X_W_pelvis.linear(), p_.pelvis_tilt_gain);

  const Eigen::VectorXd q_prev = q_c_;
  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& idx = leg_index_[side];
    Eigen::VectorXd q0(idx.size());
    for (std::size_t i = 0; i < idx.size(); ++i) q0[i] = q_c_[idx[i]];
    // A swinging foot may pitch within the ankle's range; a standing one must lie flat.
    const double rotation_weight = out.balance.swinging[std::size_t(side)] ? 0.3 : 1.0;
    const auto ik = legs_[side].solve(X_WP.inverse() * out.balance.X_W_ankle[side], Eigen::Vector3d::Zero(),
                                      q0, p_.ik_iterations, rotation_weight);
    for (std::size_t i = 0; i < idx.size(); ++i) q_c_[idx[i]] = ik.q[i];
  }
  out.q_c = q_c_;
  out.qdot_c = (q_c_ - q_prev) / dt;
  last_balance_ = out.balance;
  return out;
}

}  // namespace duet::human
