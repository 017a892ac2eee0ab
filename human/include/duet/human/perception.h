#pragma once
// The follower's senses and decision. Each channel (haptic: hand force and hand displacement;
// visual: the robot's torso yaw, base sway and feet; audio: speech) sees the world through a
// reaction delay, a detection threshold and seeded sensory noise (docs/parameters.md gives
// each value's source). Detections are evidence over the 6 steps of the pattern the follower
// knows; a prior from its familiarity with the pattern, which grows with exposure, completes
// a posterior whose best step it takes. World frame W (x from the robot towards the follower).

#include <Eigen/Core>

#include <array>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace duet::human {

struct Word;  // speech.h

/// One step of the pattern as the follower must perform it (box_step.md, follower table).
struct PatternStep {
  int foot = 0;                                   ///< follower's foot: 0 left, 1 right
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  ///< world, m
  int robot_foot = 0;                             ///< the robot's stepping foot (mirror)
  int torso_yaw_sign = 0;                         ///< sign of the robot's TR yaw for this step
  // No phrase: what a spoken description means the follower works out from its words and the
  // step's displacement in its own frame (speech.h), not from a table of sentences.
};

/// What reaches the follower's senses at time t (true, undelayed values).
struct WorldCues {
  double t = 0;
  /// Force the robot exerts on each follower hand (0 left, 1 right), horizontal, W, N.
  std::array<Eigen::Vector2d, 2> hand_force{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  /// Each hand's position relative to the follower's trunk, horizontal, in fixed W axes, m.
  std::array<Eigen::Vector2d, 2> hand_offset{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  /// The follower trunk's left, unit, in hand_offset's axes: the hands' lateral spacing is
  /// (hand_offset[0] - hand_offset[1]) . follower_left.
  Eigen::Vector2d follower_left = Eigen::Vector2d::UnitY();
  double robot_torso_yaw = 0;                     ///< rad, torso relative to the robot base
  Eigen::Vector2d robot_base_offset = Eigen::Vector2d::Zero();  ///< base minus feet midpoint, W, m
  std::array<Eigen::Vector2d, 2> robot_feet{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  ///< W, m
};

/// A sentence the robot says: its words as spoken (robot::StepCue::speech, e.g. "Three",
/// "Step back and left", "One. Step back"), from t_start (s) for duration_s (s). What they mean
/// is the follower's to work out (speech.h).
struct SpeechCue {
  double t_start = 0, duration_s = 0;
  std::string words;
};

struct ChannelParams {
  bool enabled = true;
  double delay_s = 0.15;      ///< reaction delay (stimulus to motor response)
  double delay_sd_s = 0.02;   ///< trial-to-trial variability of the delay
  double threshold = 0.5;     ///< detection threshold, in the channel's unit
  double direction_sd_rad = 0.26;  ///< noise of a perceived direction
};

struct PerceptionParams {
  /// N (change of hand force). Off: the dance's own hand forces match the cues' (docs/follower.md).
  ChannelParams force{false, 0.14, 0.02, 0.5, 0.26};
  double force_weber_fraction = 0.1;                        ///< threshold >= this x baseline
  ChannelParams displacement{true, 0.14, 0.02, 0.01, 0};    ///< m (change of the hands' spacing)
  ChannelParams torso{true, 0.19, 0.02, 0.035, 0};          ///< rad (robot torso yaw)
  ChannelParams sway{true, 0.19, 0.02, 0.02, 0};            ///< m (robot base over its feet)
  ChannelParams feet{true, 0.19, 0.02, 0.02, 0.17};         ///< m (robot swing-foot travel)
  ChannelParams audio{true, 0.15, 0.02, 0, 0};              ///< after the sentence ends
  double baseline_tau_s = 0.5;    ///< force and torso-yaw changes are measured against this low-pass
  /// The hands' spacing is measured against its own low-pass, shorter: a slow drift of the
  /// leader's hands is not felt as a cue (imposed movements are detected at larger
  /// angles the slower they are, Hall & McCloskey 1983). docs/parameters.md.
  double spacing_baseline_tau_s = 0.35;
  double haptic_hold_s = 0.1;     ///< a haptic change must last this long to be felt as a cue
  /// Nothing is detected before this time: the partners settle into the hold first (the
  /// robot's plan holds still for its first 1.6 s).
  double attend_after_s = 1.0;
  double speech_error_rate = 0.02;///< a heard content word taken for another of its set
  double side_likelihood = 0.3;   ///< likelihood of a step on the other side than felt
  /// ... whose cue would move the hands' spacing the other way than felt; and of one whose cue
  /// is along the arms (forward or back: no lateral push), which tells little.
  double spacing_likelihood = 0.2, spacing_neutral_likelihood = 0.5;
  double torso_likelihood = 0.15; ///< ... whose TR sign disagrees with the one seen
  double sway_likelihood = 0.25;  ///< ... whose foot disagrees with the sway seen
  double feet_likelihood = 0.02;  ///< ... whose foot disagrees with the robot foot seen moving
  /// Familiarity with the pattern, 0..1: f = 1 - (1 - f0) exp(-steps / learning_steps).
  double familiarity0 = 0.3;
  double learning_steps = 60;
  double prior_unfamiliar_ratio = 0.9;  ///< prior of an unexpected step: 1 - ratio * f
};

/// The follower's perception channels (PerceptionParams' ChannelParams by name); None where
/// no percept applies (a FollowerEvent that is not a decision).
enum class PerceptChannel { None, Force, Displacement, Torso, Sway, Feet, Audio };
/// The channel's name as written to events.csv: "force", "displacement", "torso", "sway",
/// "feet", "audio" ("none" for None).
const char* toString(PerceptChannel c);
/// Haptic channels: the hands' force and displacement.
inline bool isHaptic(PerceptChannel c) { return c == PerceptChannel::Displacement || c == PerceptChannel::Force; }

/// One detection, as evidence.
struct Percept {
  double t = 0;                 ///< when it reaches the decision (stimulus + delay)
  double t_stimulus = 0;        ///< when the stimulus crossed the threshold
  PerceptChannel channel = PerceptChannel::None;
  std::vector<double> likelihood;  ///< one per pattern step
  double salience = 0;          ///< magnitude over threshold (>= 1)
};

class Perception {
 public:
  Perception(PerceptionParams p, std::vector<PatternStep> pattern, unsigned seed);

  /// Feeds the world at t (call once per control tick, t increasing).
  void observe(const WorldCues& w);
  /// Hears a sentence (speech.h's lexicon): each content word, misheard within its closed set
  /// with probability speech_error_rate, gives evidence; the words are taken as spread evenly
  /// over the sentence, and the percept's stimulus is the end of the last content word.
  /// @return whether a percept came of it (false: audio off, no content word, or said
  /// before attend_after_s).
  bool hear(const SpeechCue& s);
  /// The follower's heading (rad, its forward's yaw in W): spoken directions are its own.
  void setHeading(double yaw) { heading_ = yaw; }
  /// Percepts that reached the decision by t, in order, removed from the queue.
  std::vector<Percept> takePercepts(double t);
  /// Familiarity with the pattern (0..1): how much a heard step count tells.
  void setFamiliarity(double f) { familiarity_ = f; }
  /// While the follower steps, the hand forces and offsets its own motion makes are not taken
  /// for the partner's (sensory attenuation of self-generated touch, Blakemore et al. 1998).
  void setSelfMotion(bool moving) { self_motion_ = moving; }
  const PerceptionParams& params() const { return p_; }
  const std::vector<PatternStep>& pattern() const { return pattern_; }
  /// Robot steps seen to end (a departed robot foot at rest again) by stimulus time t; what
  /// happens after the k-th landing belongs to the robot's step k + 1. Needs the feet channel.
  int countRobotLandings(double t) const;
  bool seesRobotLandings() const { return p_.feet.enabled; }

 private:
  double draw(double sd);
  double delay(const ChannelParams& c);
  Eigen::Vector2d noisyDirection(const Eigen::Vector2d& v, double sd);
  std::vector<double> directionLikelihood(const Eigen::Vector2d& u, double sd, int side, double side_l) const;
  std::vector<double> spacingLikelihood(int sign, const Eigen::Vector2d& follower_left) const;
  // observe()'s channels, in the order they draw noise. a: the baseline low-pass's weight for
  // the tick (baseline_tau_s); dt (s): the tick.
  /// Haptic force: one hand's change against the other's, held haptic_hold_s.
  void observeForce(const WorldCues& w, double a);
  /// Haptic displacement: a change of the hands' lateral spacing, held haptic_hold_s.
  void observeSpacing(const WorldCues& w, double dt);
  /// Visual: a change of the robot's torso yaw; its sign against each step's change of yaw.
  void observeTorso(const WorldCues& w, double a);
  /// Visual: the robot's base swaying over one foot (the other steps).
  void observeSway(const WorldCues& w);
  /// Visual: a robot foot leaving its rest, and its direction; records landings.
  void observeFeet(const WorldCues& w, double dt);
  /// The hands' lateral spacing, (left - right) along the follower's left, m.
  static double calcSpacing(const WorldCues& w);
  /// Queues p by arrival; false (dropped) when it was stimulated before attend_after_s.
  bool push(Percept p);
  /// `w`, or with probability speech_error_rate another word of its closed set.
  Word mishear(const Word& w);

  PerceptionParams p_;
  std::vector<PatternStep> pattern_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<Percept> pending_;
  // Each detector fires once when its signal crosses the threshold and re-arms when the
  // signal is back below half of it (edge-triggered, with hysteresis).
  std::array<Eigen::Vector2d, 2> force_base_;
  double spacing_base_ = 0, spacing_above_since_ = 0;  ///< the hands' spacing along follower_left, m
  bool armed_spacing_ = true;
  double yaw_base_ = 0;
  double force_above_since_ = 0;
  bool first_ = true;
  double t_last_ = 0;
  double familiarity_ = 0;
  bool self_motion_ = false;
  double heading_ = 0;  ///< rad, the follower's forward in W (setHeading)
  bool armed_force_ = true, armed_torso_ = true, armed_sway_ = true;
  std::array<bool, 2> armed_feet_{true, true};
  std::array<Eigen::Vector2d, 2> feet_rest_, feet_last_;
  std::vector<double> landings_;  ///< times robot feet came to rest after a departure
};

/// Combines percepts with the pattern prior: the follower's belief about the next step.
class Decision {
 public:
  Decision(const PerceptionParams& p, int pattern_size);
  /// Starts a new step's belief; `expected` is the pattern index the follower expects next.
  void reset(int expected, double familiarity);
  void add(const Percept& p);
  int best() const;
  /// The best among the steps of the pattern that move `foot` (0 left, 1 right).
  int bestForFoot(const std::vector<PatternStep>& pattern, int foot) const;
  double confidence() const { return posterior(best()); }  ///< posterior of best()
  /// Normalised posterior of step h, P(h | evidence so far).
  double posterior(int h) const;
  double logPosterior(int h) const { return log_post_[std::size_t(h)]; }  ///< unnormalised
  int expected() const { return expected_; }  ///< reset()'s expected step, in 0..size-1
  int numPercepts() const { return n_; }
  /// The follower's familiarity after `steps` steps of exposure.
  static double familiarity(const PerceptionParams& p, double steps);

 private:
  double prior_ratio_;
  std::vector<double> log_post_;
  int n_ = 0, expected_ = 0;
};

}  // namespace duet::human
