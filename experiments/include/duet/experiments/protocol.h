#pragma once
// The study's protocol (method.md §6) for a population of virtual participants: 13 trials in 3
// blocks, order randomised within each block per participant, each trial danced with the
// participant's own follower, the questionnaire answered from what that follower felt
// (questionnaire.h), and the preference metric P. docs/protocol.md has the participant model and
// its sources.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "duet/experiments/sweep.h"
#include "duet/robot/robot.h"

namespace duet::experiments {

/// Deterministic on every platform (the standard distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();     ///< splitmix64
  double uniform();         ///< [0, 1)
  double normal();          ///< standard normal (Box-Muller)
  int below(int n);         ///< [0, n)
  double triangular(double lo, double mode, double hi);

 private:
  std::uint64_t state_;
};

/// One of the study's 13 trials.
struct StudyTrial {
  int id = 0;       ///< 1..13, the order of method.md §6
  int block = 0;    ///< 1..3
  std::string signals;
};
const std::vector<StudyTrial>& studyTrials();
constexpr int kBlocks = 3;

/// The sizes of the participants' response styles and of the post-session comfort update. None
/// is in the sources: docs/protocol.md gives each as duet's choice with its reason.
struct ResponseModelParams {
  double acquiescence_sd = 0.3;     ///< b ~ N(0, this), scale points
  double scale_use_log_sd = 0.2;    ///< log s ~ N(0, this)
  double noise_sd = 0.5;            ///< sigma of a rating, scale points, the same for everybody
  double expectation_weight = 0.5;  ///< beta of the general-comfort update, in [0, 1]
  /// @throws duet::InputError naming the CLI option of a negative, non-finite or (beta) > 1 value.
  void validate() const;
};

/// How one participant uses a 1..5 scale (Baumgartner & Steenkamp 2001's response styles as
/// an ordered-probit latent shift and spread: Liddell & Kruschke 2018).
struct ResponseStyle {
  double acquiescence = 0;  ///< b, scale points added to every answer
  double scale_use = 1;     ///< s: > 1 extreme responding, < 1 midpoint responding
  double noise_sd = 0.5;    ///< sigma, scale points, drawn once per rating
  /// delta on the [0, 1] scale: a difference smaller than the participant's own rating noise
  /// (sigma / 4, a scale point being 1/4 of [0, 1]) does not stand out.
  double indifference() const { return noise_sd / 4; }
};

struct Participant {
  int id = 0;  ///< 1..n
  std::string sex;
  int age = 0;
  double height_m = 0, mass_kg = 0;
  int dance_experience = 1, robot_experience = 1;  ///< 1..5
  double force_threshold_factor = 1, displacement_threshold_factor = 1, torso_threshold_factor = 1;
  /// Scales of the follower's arm and trunk stiffness and of its reaction delays (1: the model's
  /// population-median values; docs/protocol.md gives the spreads and the robot-experience term).
  double arm_stiffness_scale = 1, reaction_time_scale = 1;
  ResponseStyle style;
  int comfort_pre = 3;     ///< general comfort with close proximity to a humanoid, before (1..5)
  std::vector<int> order;  ///< trial ids in the order run (blocks in sequence)
};

/// The counts of method.md §6 apportioned to n (largest remainder), shuffled with the rest.
std::vector<int> apportion(const std::vector<int>& counts, int n);
/// The population: experience levels and initial comfort matching the study's counts,
/// anthropometry by sex, response styles (a stream of their own, so the other draws of a seed
/// are those they were before response styles existed).
/// @throws duet::InputError ("--participants: ...") unless 1 <= n <= 10000.
std::vector<Participant> sampleParticipants(int n, std::uint64_t seed, const ResponseModelParams& response = {});

/// The configuration keys that make a trial this participant's, with its follower. The
/// follower's familiarity starts from the steps danced in the trials before this one in the
/// participant's order, steps_per_trial each (the box step runs through every trial).
std::vector<std::pair<std::string, std::string>> participantSettings(const Participant& who, const StudyTrial& trial,
                                                                     std::uint64_t seed, int steps_per_trial);

/// What the questionnaire and trials.csv use of one run, read back from its
/// runs/NAME/metrics.json "metrics" (docs/metrics.md has each key).
struct RunOutcome {
  std::string signals, partner;
  double peak_force_N = 0;
  std::optional<double> cue_lead_time_s, cue_direction_agreement;
  std::optional<double> haptic_displacement_m, visual_torso_rad;  ///< the cue's mean magnitude
  bool safety_stop = false, fell = false, human_fell = false;
  int robot_steps = 0;
  /// The follower's comfort and confidence in [0, 1] (null without one).
  std::optional<double> comfort_proxy, confidence_proxy;
};

/// One participant's trial: what it felt and what it answered.
struct TrialRow {
  int participant = 0, position = 0;  ///< position 1..13 in its session
  StudyTrial trial;
  std::string run;  ///< folder under runs/
  RunOutcome outcome;
  double comfort = 0, confidence = 0;  ///< the latent values v in [0, 1] (the run's proxies)
  double comfort_noise = 0, confidence_noise = 0;  ///< epsilon of each rating, scale points
  int comfort_rating = 0, confidence_rating = 0;   ///< 1..5
  double felt = 0;  ///< m, the remembered score in [0, 1] (questionnaire.h)
  /// The block's final answer: this trial's weight among the n named (1/n or 0).
  double chosen_best = 0, chosen_worst = 0;
  bool abstained_best = false, abstained_worst = false;  ///< no trial named in this block
};

/// A participant's answers after the last trial and after the session.
struct SessionAnswers {
  std::vector<int> best_block, worst_block;  ///< empty: abstained
  int comfort_post = 3;
  bool dance_again = false;
};

struct SignalRow {
  std::string signals;
  int trials = 0, ratings = 0;
  double comfort_mean = 0, comfort_sd = 0, confidence_mean = 0, confidence_sd = 0, P = 3;
};

struct ProtocolSpec {
  int participants = 22;
  std::uint64_t seed = 1;
  std::string config_file;
  std::vector<std::string> sets;
  ResponseModelParams response;
  int jobs = 1;
  Shard shard;              ///< runs only the distinct trials with index % count == index
  bool merge_only = false;  ///< run nothing: the tables from the finished trials
  std::string out;
};

struct ProtocolResult {
  std::vector<Participant> participants;
  std::vector<SessionAnswers> sessions;  ///< one per participant
  std::vector<TrialRow> rows;
  std::vector<SignalRow> signals;
  int runs = 0;  ///< distinct trials (DIR/runs/ holds each once)
  int in_shard = 0, skipped = 0, ran = 0;  ///< of the runs: this shard's, already finished, run now
  std::vector<std::string> missing;        ///< runs not finished at the end (any shard)
  bool complete() const { return missing.empty(); }
  double longest_trial_s = 0;              ///< trial.duration_s of the runs, s
};

/// Checks the protocol, creates DIR and writes DIR/protocol.json (its definition, with every
/// run's name) unless there: what a shard or a Slurm submission needs first. Returns the
/// population and the runs' count (no rows). @throws duet::InputError for bad input (nothing
/// written) or a DIR that holds something else.
ProtocolResult prepareProtocol(const ProtocolSpec& spec);

/// Runs the shard's missing distinct trials into DIR/runs/NAME (each appears atomically; a
/// rerun skips the finished ones and removes killed runs' temporaries) and, once every run is
/// finished, writes DIR/{trials,signals,participants}.csv from them, so a sharded or resumed
/// protocol writes the same files as one uninterrupted run. Holds DIR's FolderLock.
/// @throws duet::InputError for bad input, std::runtime_error if a run fails (after the others).
ProtocolResult runProtocol(std::shared_ptr<const robot::RobotModel> model, const ProtocolSpec& spec,
                           const std::function<void(int, int, int)>& progress = {});

}  // namespace duet::experiments
