#pragma once
// The follower's senses and decision. Each channel (haptic: hand force and hand displacement;
// visual: the robot's torso yaw, base sway and feet; audio: speech) sees the world through a
// reaction delay, a detection threshold and seeded sensory noise (docs/parameters.md gives
// each value's source). Each channel's threshold is the SD of its reading noise (d' = 1 at
// threshold, Green & Swets 1966): a detector's crossing of its threshold, and of each further
// multiple of it, is one noisy reading, whose Gaussian likelihood under each of the 6 steps of
// the pattern the follower knows is the evidence (docs/follower.md "Evidence from the
// thresholds"). A prior from its familiarity with the pattern, which grows with exposure,
// completes the posterior. World frame W (x from the robot towards the follower).

#include <Eigen/Core>

#include <array>
#include <cstdint>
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
  /// Detection threshold, in the channel's unit; also the SD of each reading's noise (d' = 1).
  double threshold = 0.5;
};

struct PerceptionParams {
  /// N (change of hand force). Off: the dance's own hand forces match the cues' (docs/follower.md).
  ChannelParams force{false, 0.14, 0.02, 0.5};
  double force_weber_fraction = 0.1;                        ///< threshold >= this x baseline
  ChannelParams displacement{true, 0.14, 0.02, 0.01};    ///< m (change of the hands' spacing)
  ChannelParams torso{true, 0.19, 0.02, 0.035};          ///< rad (robot torso yaw)
  ChannelParams sway{true, 0.19, 0.02, 0.02};            ///< m (robot base over its feet)
  ChannelParams feet{true, 0.19, 0.02, 0.02};            ///< m (robot swing-foot travel)
  ChannelParams audio{true, 0.15, 0.02, 0};              ///< after the sentence ends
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

/// The likelihood of a reading under each step h: the Gaussian of the reading x_read (the
/// signal plus its noise, SD sigma in each axis) about the reading step h predicts,
/// `level` x sigma along its unit direction predicted[h] (a zero vector: step h's cue would not
/// move this signal), i.e. exp(-|x_read - level sigma predicted[h]|^2 / (2 sigma^2)), scaled
/// so that the largest is 1 (only ratios are evidence). 1-D readings are the 1-vector case.
std::vector<double> calcReadingLikelihood(const Eigen::Vector2d& x_read, double sigma, int level,
                                          const std::vector<Eigen::Vector2d>& predicted);

/// One detection, as evidence.
struct Percept {
  double t = 0;                 ///< when it reaches the decision (stimulus + delay)
  double t_stimulus = 0;        ///< when the stimulus crossed the threshold
  PerceptChannel channel = PerceptChannel::None;
  std::vector<double> likelihood;  ///< one per pattern step
  double salience = 0;          ///< magnitude over threshold (>= 1)
  /// 1: the detector's first crossing of its threshold (a new episode); k > 1: the same
  /// episode's signal has grown past k thresholds (0 for speech, which has no level).
  int level = 0;
  /// When the episode's first crossing happened (its first percept's t_stimulus), s: what robot
  /// step a later level belongs to.
  double t_episode = 0;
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
  /// The leader's step period as seen by t: the time between the last two robot landings whose
  /// stimulus came by t, s (NaN before two).
  double calcRobotStepPeriod(double t) const;

 private:
  /// A detector's episode: armed until its signal crosses the threshold, then counting the
  /// thresholds the signal has passed; re-armed below half the threshold (hysteresis).
  struct Episode {
    bool armed = true;
    int level = 0;
    double t_start = 0;  ///< s, the first crossing's
    int count = 0;       ///< episodes begun so far, this one included
  };
  enum class Detector { Force, Spacing, Torso, Sway, LeftFoot, RightFoot, Audio };
  /// Each step's predicted reading direction per channel (calcReadingLikelihood's `predicted`),
  /// fixed by the pattern; the spacing's depends on the follower's heading (predictSpacing).
  struct Predictions {
    std::vector<Eigen::Vector2d> torso, sway;
    std::array<std::vector<Eigen::Vector2d>, 2> force;  ///< by the felt hand (0 left, 1 right)
    std::array<std::vector<Eigen::Vector2d>, 2> feet;   ///< by the robot foot seen moving
  };
  static Predictions predictReadings(const std::vector<PatternStep>& pattern);
  /// Seeds the noise of one reading (its delay and its error) from the perception's seed, the
  /// detector, the episode and the level (the sentence for speech).
  void seedReading(Detector d, int episode, int level);
  /// The level a reading of magnitude m reports, 0 when none: the first crossing of thr when
  /// `may_start` (level 1: the threshold is what was crossed), or, within the episode, a new
  /// multiple of thr (a jump is read at its size on the next tick). The episode ends
  /// below half the threshold when `rearm_below_half` (else the caller ends it).
  int calcNewLevel(Episode& e, double m, double thr, bool may_start, bool rearm_below_half = true) const;
  double draw(double sd);
  double delay(const ChannelParams& c);
  /// x plus Gaussian noise of SD sigma in each axis (2-D readings).
  Eigen::Vector2d read(const Eigen::Vector2d& x, double sigma);
  /// Each step's predicted direction of the hands' spacing change (its cue's push along the
  /// follower's left: +1 a pure side step of the follower's left hand, 0 forward or back).
  std::vector<Eigen::Vector2d> predictSpacing(const Eigen::Vector2d& follower_left) const;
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
  Predictions predicted_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  int sentences_ = 0;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<Percept> pending_;
  // Each detector fires once when its signal crosses the threshold and re-arms when the
  // signal is back below half of it (edge-triggered, with hysteresis).
  std::array<Eigen::Vector2d, 2> force_base_;
  double spacing_base_ = 0, spacing_above_since_ = 0;  ///< the hands' spacing along follower_left, m
  double yaw_base_ = 0;
  double force_above_since_ = 0;
  Episode force_, spacing_, torso_, sway_;
  std::array<Episode, 2> feet_;
  int force_side_ = 0;  ///< the hand of the force episode under way
  bool first_ = true;
  double t_last_ = 0, t_now_ = 0;
  double familiarity_ = 0;
  bool self_motion_ = false;
  double heading_ = 0;  ///< rad, the follower's forward in W (setHeading)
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
  /// The posterior that the next step is one of `foot`'s (0 left, 1 right): the sum over them.
  double footPosterior(const std::vector<PatternStep>& pattern, int foot) const;
  /// The foot with the larger footPosterior (the Bayes choice of the foot; ties: best()'s).
  int bestFoot(const std::vector<PatternStep>& pattern) const;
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
