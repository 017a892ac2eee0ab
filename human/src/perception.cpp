#include "duet/human/perception.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "duet/human/speech.h"
#include "duet/input_error.h"
#include "low_pass.h"

namespace duet::human {

const char* toString(PerceptChannel c) {
  switch (c) {
    case PerceptChannel::None: return "none";
    case PerceptChannel::Force: return "force";
    case PerceptChannel::Displacement: return "displacement";
    case PerceptChannel::Torso: return "torso";
    case PerceptChannel::Sway: return "sway";
    case PerceptChannel::Feet: return "feet";
    case PerceptChannel::Audio: return "audio";
  }
  return "none";
}

Perception::Perception(PerceptionParams p, std::vector<PatternStep> pattern, unsigned seed)
    : p_(p), pattern_(std::move(pattern)), rng_(seed) {
  if (pattern_.empty()) throw InputError("follower: the step pattern is empty");
}

double Perception::draw(double sd) { return sd * normal_(rng_); }

double Perception::delay(const ChannelParams& c) { return std::max(0.0, c.delay_s + draw(c.delay_sd_s)); }

Eigen::Vector2d Perception::noisyDirection(const Eigen::Vector2d& v, double sd) {
  const double a = std::atan2(v.y(), v.x()) + draw(sd);
  return {std::cos(a), std::sin(a)};
}

std::vector<double> Perception::directionLikelihood(const Eigen::Vector2d& u, double sd, int side,
                                                    double side_l) const {
  // von Mises in the angle between the perceived and the step's direction (kappa = 1 / sd^2).
  const double kappa = 1.0 / std::max(sd * sd, 1e-6);
  std::vector<double> l;
  for (const PatternStep& s : pattern_) {
    const Eigen::Vector2d d = s.displacement.normalized();
    double v = std::exp(kappa * (u.dot(d) - 1));
    if (side >= 0 && s.foot != side) v *= side_l;
    l.push_back(v);
  }
  return l;
}

bool Perception::push(Percept p) {
  if (p.t_stimulus < p_.attend_after_s) return false;
  auto at = std::upper_bound(pending_.begin(), pending_.end(), p.t,
                             [](double t, const Percept& q) { return t < q.t; });
  pending_.insert(at, std::move(p));
  return true;
}

void Perception::observe(const WorldCues& w) {
  if (first_) {
    force_base_ = w.hand_force;
    spacing_base_ = calcSpacing(w);
    yaw_base_ = w.robot_torso_yaw;
    feet_rest_ = feet_last_ = w.robot_feet;
    t_last_ = w.t;
    first_ = false;
  }
  const double dt = w.t - t_last_;
  t_last_ = w.t;
  const double a = calcLowPassWeight(dt, p_.baseline_tau_s);
  observeForce(w, a);
  observeSpacing(w, dt);
  observeTorso(w, a);
  observeSway(w);
  observeFeet(w, dt);
}

void Perception::observeForce(const WorldCues& w, double a) {
  // Haptic force: a hand signal moves one hand against the other; both hands moving together is
  // the partner's body swaying (read as a weight shift, like the visual sway). Changes are taken
  // against a slow baseline.
  // A change must last haptic_hold_s: the thumps of landing feet pass, a hand signal stays.
  const ChannelParams& c = p_.force;
  const std::array<Eigen::Vector2d, 2>& x = w.hand_force;
  std::array<Eigen::Vector2d, 2>& base = force_base_;
  const std::array<Eigen::Vector2d, 2> d{x[0] - base[0], x[1] - base[1]};
  const int side = d[1].norm() > d[0].norm() ? 1 : 0;
  const Eigen::Vector2d diff = d[side] - d[1 - side];
  const double thr = std::max(c.threshold, p_.force_weber_fraction * base[side].norm());
  const double m = diff.norm();
  if (m <= thr) force_above_since_ = w.t;
  if (c.enabled && armed_force_ && m > thr && w.t - force_above_since_ >= p_.haptic_hold_s && !self_motion_) {
    armed_force_ = false;
    push({w.t + delay(c), w.t, PerceptChannel::Force,
          directionLikelihood(noisyDirection(diff, c.direction_sd_rad), c.direction_sd_rad, side,
                              p_.side_likelihood),
          m / thr});
  } else if (m < 0.5 * thr) {
    armed_force_ = true;
  }
  for (int i = 0; i < 2; ++i) base[i] += a * (x[i] - base[i]);
}

void Perception::observeTorso(const WorldCues& w, double a) {
  // Visual: a change of the robot's torso yaw. Its direction is the evidence: the pattern
  // turns the torso from the previous step's yaw to this step's, so a step whose yaw differs
  // from its predecessor's in the seen direction is the likely one.
  const double dyaw = w.robot_torso_yaw - yaw_base_;
  if (p_.torso.enabled && armed_torso_ && std::abs(dyaw) > p_.torso.threshold) {
    armed_torso_ = false;
    const int seen = dyaw + draw(0.25 * p_.torso.threshold) > 0 ? 1 : -1;
    const int n = int(pattern_.size());
    std::vector<double> l;
    for (int h = 0; h < n; ++h) {
      const int change = pattern_[std::size_t(h)].torso_yaw_sign - pattern_[std::size_t((h + n - 1) % n)].torso_yaw_sign;
      l.push_back(change != 0 && (change > 0) == (seen > 0) ? 1.0 : p_.torso_likelihood);
    }
    push({w.t + delay(p_.torso), w.t, PerceptChannel::Torso, l, std::abs(dyaw) / p_.torso.threshold});
  } else if (std::abs(dyaw) < 0.5 * p_.torso.threshold) {
    armed_torso_ = true;
  }
  yaw_base_ += a * (w.robot_torso_yaw - yaw_base_);
}

void Perception::observeSway(const WorldCues& w) {
  // Visual: the robot's base swaying over one foot frees the other.
  const double sway = w.robot_base_offset.y();
  if (p_.sway.enabled && armed_sway_ && std::abs(sway) > p_.sway.threshold) {
    armed_sway_ = false;
    const int robot_foot = sway > 0 ? 1 : 0;  // over the left foot: the right one steps
    std::vector<double> l;
    for (const PatternStep& s : pattern_) l.push_back(s.robot_foot == robot_foot ? 1.0 : p_.sway_likelihood);
    push({w.t + delay(p_.sway), w.t, PerceptChannel::Sway, l, std::abs(sway) / p_.sway.threshold});
  } else if (std::abs(sway) < 0.5 * p_.sway.threshold) {
    armed_sway_ = true;
  }
}

void Perception::observeFeet(const WorldCues& w, double dt) {
  // Visual: a robot foot leaving its rest position, and where it goes.
  for (int f = 0; f < 2; ++f) {
    const double speed = dt > 0 ? (w.robot_feet[f] - feet_last_[f]).norm() / dt : 0;
    feet_last_[f] = w.robot_feet[f];
    const Eigen::Vector2d d = w.robot_feet[f] - feet_rest_[f];
    if (p_.feet.enabled && armed_feet_[f] && d.norm() > p_.feet.threshold) {
      armed_feet_[f] = false;
      std::vector<double> l = directionLikelihood(noisyDirection(d, p_.feet.direction_sd_rad),
                                                  p_.feet.direction_sd_rad, -1, 1);
      for (std::size_t h = 0; h < pattern_.size(); ++h)
        if (pattern_[h].robot_foot != f) l[h] *= p_.feet_likelihood;
      push({w.t + delay(p_.feet), w.t, PerceptChannel::Feet, l, d.norm() / p_.feet.threshold});
    }
    if (speed < 0.01) {  // at rest (m/s): a new departure can be seen
      if (!armed_feet_[f]) landings_.push_back(w.t);  // a departed foot came to rest: landed
      feet_rest_[f] = w.robot_feet[f];
      armed_feet_[f] = true;
    }
  }
}

std::vector<double> Perception::spacingLikelihood(int sign, const Eigen::Vector2d& left) const {
  // Step h's cue moves the follower hand on the robot's cueing hand (the robot's left hand
  // carries the follower's right) along the step: the spacing p_left - p_right changes by
  // +u for the follower's left hand, -u for its right.
  std::vector<double> l;
  for (const PatternStep& s : pattern_) {
    const double along = (s.robot_foot == 0 ? -1.0 : 1.0) * s.displacement.normalized().dot(left);
    if (std::abs(along) < 0.3) l.push_back(p_.spacing_neutral_likelihood);  // along the arms
    else l.push_back((along > 0) == (sign > 0) ? 1.0 : p_.spacing_likelihood);
  }
  return l;
}

double Perception::calcSpacing(const WorldCues& w) {
  return (w.hand_offset[0] - w.hand_offset[1]).dot(w.follower_left);
}

void Perception::observeSpacing(const WorldCues& w, double dt) {
  // Haptic displacement: a hand signal pushes one hand towards the other or pulls it away, which
  // changes the hands' lateral spacing; the partners' sway and the follower's own steps move both
  // hands together and leave it (measured in the dance without a cue: under 5 mm in 0.5 s, and
  // 8 mm under TR's torso turn; under HW at 1.5 N 17-30 mm for the side and diagonal steps).
  const ChannelParams& c = p_.displacement;
  const double spacing = calcSpacing(w);
  const double d = spacing - spacing_base_;
  const double m = std::abs(d);
  if (m <= c.threshold) spacing_above_since_ = w.t;
  if (c.enabled && armed_spacing_ && m > c.threshold && w.t - spacing_above_since_ >= p_.haptic_hold_s &&
      !self_motion_) {
    armed_spacing_ = false;
    const int seen = d + draw(0.25 * c.threshold) > 0 ? 1 : -1;
    push({w.t + delay(c), w.t, PerceptChannel::Displacement, spacingLikelihood(seen, w.follower_left), m / c.threshold});
  } else if (m < 0.5 * c.threshold) {
    armed_spacing_ = true;
  }
  spacing_base_ += calcLowPassWeight(dt, p_.spacing_baseline_tau_s) * (spacing - spacing_base_);
}

Word Perception::mishear(const Word& w) {
  std::uniform_real_distribution<double> u(0, 1);
  if (u(rng_) >= p_.speech_error_rate) return w;
  const std::vector<Word> set = confusionSet(w);
  std::uniform_int_distribution<int> pick(1, int(set.size()));
  return set[std::size_t(pick(rng_) - 1)];
}

bool Perception::hear(const SpeechCue& s) {
  if (!p_.audio.enabled) return false;
  const std::vector<std::string> words = splitWords(s.words);
  const int n = int(pattern_.size());
  std::vector<double> l(std::size_t(n), 1.0);
  std::vector<Word> directions;
  int last = -1;  // index of the last content word
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::optional<Word> meant = lookUpWord(words[i]);
    if (!meant) continue;
    const Word heard = mishear(*meant);
    last = int(i);
    if (heard.kind == Word::Kind::Count) {
      const auto c = calcCountLikelihood(heard.count, n, familiarity_, p_.speech_error_rate);
      for (int h = 0; h < n; ++h) l[std::size_t(h)] *= c[std::size_t(h)];
    } else {
      directions.push_back(heard);
    }
  }
  if (last < 0) return false;
  if (!directions.empty()) {
    const Eigen::Vector2d forward(std::cos(heading_), std::sin(heading_));
    const auto d = calcDescriptionLikelihood(directions, pattern_, forward, p_.speech_error_rate);
    for (int h = 0; h < n; ++h) l[std::size_t(h)] *= d[std::size_t(h)];
  }
  // Words spread evenly over the sentence: the last content word ends at this share of it.
  const double t_end = s.t_start + s.duration_s * double(last + 1) / double(words.size());
  return push({t_end + delay(p_.audio), t_end, PerceptChannel::Audio, l, 1.0});
}

int Perception::countRobotLandings(double t) const {
  return int(std::upper_bound(landings_.begin(), landings_.end(), t) - landings_.begin());
}

std::vector<Percept> Perception::takePercepts(double t) {
  std::vector<Percept> out;
  while (!pending_.empty() && pending_.front().t <= t) {
    out.push_back(std::move(pending_.front()));
    pending_.pop_front();
  }
  return out;
}

Decision::Decision(const PerceptionParams& p, int pattern_size)
    : prior_ratio_(p.prior_unfamiliar_ratio), log_post_(pattern_size, 0.0) {}

void Decision::reset(int expected, double familiarity) {
  const int n = int(log_post_.size());
  expected_ = ((expected % n) + n) % n;
  for (int h = 0; h < n; ++h)
    log_post_[h] = h == expected_ ? 0.0 : std::log(std::max(1e-9, 1 - prior_ratio_ * familiarity));
  n_ = 0;
}

void Decision::add(const Percept& p) {
  for (std::size_t h = 0; h < log_post_.size(); ++h)
    log_post_[h] += std::log(std::max(p.likelihood[h], 1e-12));
  ++n_;
}

int Decision::best() const {
  return int(std::max_element(log_post_.begin(), log_post_.end()) - log_post_.begin());
}

int Decision::bestForFoot(const std::vector<PatternStep>& pattern, int foot) const {
  int best = -1;
  for (std::size_t h = 0; h < log_post_.size() && h < pattern.size(); ++h)
    if (pattern[h].foot == foot && (best < 0 || log_post_[h] > log_post_[std::size_t(best)])) best = int(h);
  return best < 0 ? this->best() : best;
}

double Decision::posterior(int h) const {
  const double m = log_post_[std::size_t(best())];
  double sum = 0;
  for (double l : log_post_) sum += std::exp(l - m);
  return std::exp(log_post_[std::size_t(h)] - m) / sum;
}

double Decision::familiarity(const PerceptionParams& p, double steps) {
  return 1 - (1 - p.familiarity0) * std::exp(-steps / p.learning_steps);
}

}  // namespace duet::human
