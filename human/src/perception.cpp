#include "duet/human/perception.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "duet/human/speech.h"
#include "duet/input_error.h"
#include "duet/splitmix.h"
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
    : p_(p), pattern_(std::move(pattern)), predicted_(predictReadings(pattern_)), seed_(seed) {
  if (pattern_.empty()) throw InputError("follower: the step pattern is empty");
  // A threshold is its readings' noise SD (calcReadingLikelihood divides by it).
  for (const auto& [name, c] : {std::pair<const char*, const ChannelParams&>{"force", p_.force},
                                {"displacement", p_.displacement}, {"torso", p_.torso}, {"sway", p_.sway},
                                {"feet", p_.feet}})
    if (c.enabled && !(c.threshold > 0))
      throw InputError(std::string("follower: the ") + name + " threshold must be > 0, not " + std::to_string(c.threshold));
}

void Perception::seedReading(Detector d, int episode, int level) {
  // Each reading's noise is its own, so a threshold grazed at one step size and not at
  // another changes that reading only.
  rng_.seed(splitmix64(seed_ ^ (std::uint64_t(d) << 56) ^ (std::uint64_t(std::uint32_t(episode)) << 16) ^
                       std::uint64_t(level)));
  normal_.reset();
}

double Perception::draw(double sd) { return sd * normal_(rng_); }

double Perception::delay(const ChannelParams& c) { return std::max(0.0, c.delay_s + draw(c.delay_sd_s)); }

Eigen::Vector2d Perception::read(const Eigen::Vector2d& x, double sigma) {
  const double ex = draw(sigma);
  return x + Eigen::Vector2d(ex, draw(sigma));
}

Perception::Predictions Perception::predictReadings(const std::vector<PatternStep>& pattern) {
  Predictions r;
  const int n = int(pattern.size());
  for (int h = 0; h < n; ++h) {
    const PatternStep& s = pattern[std::size_t(h)];
    const Eigen::Vector2d along = s.displacement.normalized();
    // The torso turns from the previous step's yaw to this one's: the sign of that change.
    const int change = s.torso_yaw_sign - pattern[std::size_t((h + n - 1) % n)].torso_yaw_sign;
    r.torso.emplace_back(change > 0 ? 1.0 : change < 0 ? -1.0 : 0.0, 0.0);
    // Over its left foot (+y) the robot's right foot steps.
    r.sway.emplace_back(s.robot_foot == 1 ? 1.0 : -1.0, 0.0);
    for (int i = 0; i < 2; ++i) {
      // The cue pushes the hand of the step's own foot along the step; the other hand reads 0.
      r.force[std::size_t(i)].push_back(s.foot == i ? along : Eigen::Vector2d::Zero());
      // The robot foot of the step moves along it; the other stays.
      r.feet[std::size_t(i)].push_back(s.robot_foot == i ? along : Eigen::Vector2d::Zero());
    }
  }
  return r;
}

int Perception::calcNewLevel(Episode& e, double m, double thr, bool may_start, bool rearm_below_half) const {
  if (e.armed) {
    if (!may_start || !(m > thr)) return 0;
    e.armed = false;
    e.t_start = t_now_;
    ++e.count;
    return e.level = 1;
  }
  if (rearm_below_half && m < 0.5 * thr) {
    e.armed = true;
    e.level = 0;
    return 0;
  }
  const int k = int(std::floor(m / thr));
  if (k <= e.level) return 0;
  return e.level = k;
}

std::vector<double> calcReadingLikelihood(const Eigen::Vector2d& x_read, double sigma, int level,
                                          const std::vector<Eigen::Vector2d>& predicted) {
  const double mu = level * sigma;
  std::vector<double> log_l;
  for (const Eigen::Vector2d& d : predicted) log_l.push_back(-(x_read - mu * d).squaredNorm() / (2 * sigma * sigma));
  const double top = *std::max_element(log_l.begin(), log_l.end());
  for (double& v : log_l) v = std::exp(v - top);
  return log_l;
}

bool Perception::push(Percept p) {
  if (p.t_episode < p_.attend_after_s) return false;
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
  t_last_ = t_now_ = w.t;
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
  if (force_.armed) force_side_ = d[1].norm() > d[0].norm() ? 1 : 0;
  const int side = force_side_;
  const Eigen::Vector2d diff = d[side] - d[1 - side];
  const double thr = std::max(c.threshold, p_.force_weber_fraction * base[side].norm());
  const double m = diff.norm();
  if (m <= thr) force_above_since_ = w.t;
  const bool felt = c.enabled && w.t - force_above_since_ >= p_.haptic_hold_s && !self_motion_;
  if (const int level = calcNewLevel(force_, m, thr, felt); level > 0 && felt) {
    seedReading(Detector::Force, force_.count, level);
    push({w.t + delay(c), w.t, PerceptChannel::Force,
          calcReadingLikelihood(read(diff, thr), thr, level, predicted_.force[std::size_t(side)]),
          m / thr, level, force_.t_start});
  }
  for (int i = 0; i < 2; ++i) base[i] += a * (x[i] - base[i]);
}

void Perception::observeTorso(const WorldCues& w, double a) {
  // Visual: a change of the robot's torso yaw. The pattern turns the torso from the previous
  // step's yaw to this step's, so step h predicts a change of the sign of that difference.
  const ChannelParams& c = p_.torso;
  const double dyaw = w.robot_torso_yaw - yaw_base_;
  if (const int level = calcNewLevel(torso_, std::abs(dyaw), c.threshold, c.enabled); level > 0 && c.enabled) {
    seedReading(Detector::Torso, torso_.count, level);
    const Eigen::Vector2d x(dyaw + draw(c.threshold), 0.0);
    push({w.t + delay(c), w.t, PerceptChannel::Torso, calcReadingLikelihood(x, c.threshold, level, predicted_.torso),
          std::abs(dyaw) / c.threshold, level, torso_.t_start});
  }
  yaw_base_ += a * (w.robot_torso_yaw - yaw_base_);
}

void Perception::observeSway(const WorldCues& w) {
  // Visual: the robot's base swaying over one foot frees the other: over its left foot (+y),
  // its right foot steps.
  const ChannelParams& c = p_.sway;
  const double sway = w.robot_base_offset.y();
  if (const int level = calcNewLevel(sway_, std::abs(sway), c.threshold, c.enabled); level > 0 && c.enabled) {
    seedReading(Detector::Sway, sway_.count, level);
    const Eigen::Vector2d x(sway + draw(c.threshold), 0.0);
    push({w.t + delay(c), w.t, PerceptChannel::Sway, calcReadingLikelihood(x, c.threshold, level, predicted_.sway),
          std::abs(sway) / c.threshold, level, sway_.t_start});
  }
}

void Perception::observeFeet(const WorldCues& w, double dt) {
  // Visual: a robot foot leaving its rest position, and where it goes. Step h moves the robot
  // foot of its own along its displacement; the other foot stays (reads 0).
  const ChannelParams& c = p_.feet;
  for (int f = 0; f < 2; ++f) {
    const double speed = dt > 0 ? (w.robot_feet[f] - feet_last_[f]).norm() / dt : 0;
    feet_last_[f] = w.robot_feet[f];
    const Eigen::Vector2d d = w.robot_feet[f] - feet_rest_[f];
    Episode& e = feet_[std::size_t(f)];
    // Re-armed only at rest (below): a foot's travel is measured from where it rested.
    if (const int level = calcNewLevel(e, d.norm(), c.threshold, c.enabled, false); level > 0 && c.enabled) {
      seedReading(f == 0 ? Detector::LeftFoot : Detector::RightFoot, e.count, level);
      push({w.t + delay(c), w.t, PerceptChannel::Feet,
            calcReadingLikelihood(read(d, c.threshold), c.threshold, level, predicted_.feet[std::size_t(f)]),
            d.norm() / c.threshold, level,
            e.t_start});
    }
    if (speed < 0.01) {  // at rest (m/s): a new departure can be seen
      if (!e.armed) landings_.push_back(w.t);  // a departed foot came to rest: landed
      feet_rest_[f] = w.robot_feet[f];
      e.armed = true;  // a new episode at the next departure (count kept: each has its own noise)
      e.level = 0;
    }
  }
}

std::vector<Eigen::Vector2d> Perception::predictSpacing(const Eigen::Vector2d& left) const {
  // Step h's cue moves the follower hand on the robot's cueing hand (the robot's left hand
  // carries the follower's right) along the step: the spacing p_left - p_right changes by
  // +u for the follower's left hand, -u for its right; only u's part along `left` counts.
  std::vector<Eigen::Vector2d> predicted;
  for (const PatternStep& s : pattern_)
    predicted.emplace_back((s.robot_foot == 0 ? -1.0 : 1.0) * s.displacement.normalized().dot(left), 0.0);
  return predicted;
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
  const bool felt = c.enabled && w.t - spacing_above_since_ >= p_.haptic_hold_s && !self_motion_;
  if (const int level = calcNewLevel(spacing_, m, c.threshold, felt); level > 0 && felt) {
    seedReading(Detector::Spacing, spacing_.count, level);
    const Eigen::Vector2d x(d + draw(c.threshold), 0.0);
    push({w.t + delay(c), w.t, PerceptChannel::Displacement,
          calcReadingLikelihood(x, c.threshold, level, predictSpacing(w.follower_left)), m / c.threshold, level,
          spacing_.t_start});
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
  seedReading(Detector::Audio, ++sentences_, 0);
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
  return push({t_end + delay(p_.audio), t_end, PerceptChannel::Audio, l, 1.0, 0, t_end});
}

int Perception::countRobotLandings(double t) const {
  return int(std::upper_bound(landings_.begin(), landings_.end(), t) - landings_.begin());
}

double Perception::calcRobotStepPeriod(double t) const {
  const int n = countRobotLandings(t);
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return landings_[std::size_t(n - 1)] - landings_[std::size_t(n - 2)];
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

double Decision::footPosterior(const std::vector<PatternStep>& pattern, int foot) const {
  // One normalisation for the sum (posterior(h) normalises per call).
  const double m = log_post_[std::size_t(best())];
  double all = 0, of_foot = 0;
  for (std::size_t h = 0; h < log_post_.size(); ++h) {
    const double w = std::exp(log_post_[h] - m);
    all += w;
    if (h < pattern.size() && pattern[h].foot == foot) of_foot += w;
  }
  return of_foot / all;
}

int Decision::bestFoot(const std::vector<PatternStep>& pattern) const {
  const double left = footPosterior(pattern, 0), right = footPosterior(pattern, 1);
  if (left != right) return left > right ? 0 : 1;
  return pattern[std::size_t(best())].foot;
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
