#pragma once
// The study's protocol (method.md §6) for a population of virtual participants: 13 trials in 3
// blocks, order randomised within each block per participant, ratings and best/worst choices
// made from the participant's own comfort and confidence proxies, and the preference metric P.
// docs/protocol.md has the participant model and its sources.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "duet/experiments/metrics.h"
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

enum class Partner { None, Human };
/// @throws duet::InputError ("--partner: ...").
Partner parsePartner(const std::string& name);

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
  std::vector<int> order;         ///< trial ids in the order run (blocks in sequence)
};

/// The counts of method.md §6 apportioned to n (largest remainder), shuffled with the rest.
std::vector<int> apportion(const std::vector<int>& counts, int n);
/// The population: experience levels matching the study's counts, anthropometry by sex.
std::vector<Participant> sampleParticipants(int n, std::uint64_t seed);

/// The configuration keys that make a trial this participant's (none without a human partner).
/// The follower's familiarity starts from the steps danced in the trials before this one in
/// the participant's order, steps_per_trial each (the box step runs through every trial).
std::vector<std::pair<std::string, std::string>> participantSettings(const Participant& who, Partner partner,
                                                                     const StudyTrial& trial, std::uint64_t seed,
                                                                     int steps_per_trial);

struct ProtocolSpec {
  int participants = 22;
  std::uint64_t seed = 1;
  std::string config_file;
  std::vector<std::string> sets;
  Partner partner = Partner::Human;  ///< the follower, as `duet trial` has by default
  int jobs = 1;
  std::string out;
};

/// One participant's trial: the proxies it felt and what it chose.
struct TrialRow {
  int participant = 0, position = 0;  ///< position 1..13 in its session
  StudyTrial trial;
  std::string run;  ///< folder under runs/
  double comfort = 0, confidence = 0;
  int comfort_rating = 0, confidence_rating = 0;
  bool best = false, worst = false;  ///< its final best/worst of the block
  TrialMetrics metrics;
};

struct SignalRow {
  std::string signals;
  int trials = 0, ratings = 0;
  double comfort_mean = 0, comfort_sd = 0, confidence_mean = 0, confidence_sd = 0, P = 3;
};

/// A participant's best and worst of the block so far, updated after each trial by the score
/// (comfort + confidence) / 2; a later trial replaces a choice only when strictly better/worse.
void chooseBestWorst(std::vector<TrialRow*>& block_rows_in_order);
/// P = 3 + (2 / n_p) sum(best - worst) per study trial, and the per-signal means and SDs.
std::vector<SignalRow> summariseSignals(const std::vector<TrialRow>& rows, int n_participants);
/// 1..5 from a proxy in [0, 1]: round(1 + 4 x).
int ratingFromProxy(double proxy);

struct ProtocolResult {
  std::vector<Participant> participants;
  std::vector<TrialRow> rows;
  std::vector<SignalRow> signals;
  int runs = 0;  ///< distinct trials simulated
};

/// Runs the protocol and writes DIR/{trials,signals,participants}.csv and DIR/runs/ (each
/// distinct trial once); DIR appears atomically when everything is done.
ProtocolResult runProtocol(std::shared_ptr<const robot::RobotModel> model, const ProtocolSpec& spec,
                           const std::function<void(int, int, int)>& progress = {});

}  // namespace duet::experiments
