// The protocol's population (protocol.h): the seeded random numbers, the study's trials, the
// virtual participants and the configuration keys that make a trial one participant's.
#include <algorithm>
#include <cmath>

#include "duet/experiments/config.h"
#include "duet/experiments/protocol.h"
#include "duet/human/perception.h"
#include "duet/input_error.h"
#include "duet/io.h"
#include "duet/splitmix.h"

namespace duet::experiments {

// ---- random numbers -----------------------------------------------------------------------------

Rng::Rng(std::uint64_t seed) : state_(seed) {}

std::uint64_t Rng::next() {
  const std::uint64_t x = state_;
  state_ += 0x9E3779B97F4A7C15ULL;
  return splitmix64(x);
}

double Rng::uniform() { return double(next() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  const double u1 = 1 - uniform(), u2 = uniform();  // u1 in (0, 1]
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

int Rng::below(int n) { return int(uniform() * n); }

double Rng::triangular(double lo, double mode, double hi) {
  const double u = uniform(), f = (mode - lo) / (hi - lo);
  return u < f ? lo + std::sqrt(u * (hi - lo) * (mode - lo)) : hi - std::sqrt((1 - u) * (hi - lo) * (hi - mode));
}

namespace {

template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[std::size_t(rng.below(int(i)))]);
}

// method.md §6: people per level 1..5.
const std::vector<int> kDanceCounts = {3, 9, 4, 4, 2};
const std::vector<int> kRobotCounts = {3, 7, 4, 4, 4};
// General comfort with close proximity to a humanoid before the session: 6 at 3, 7 at 4, 9 at 5.
const std::vector<int> kComfortPreCounts = {0, 0, 6, 7, 9};
// Participants' ages: 21 to 44, mean 30.2 (method.md §6); a triangular law has that range and
// mean with its mode at 3 * 30.2 - 21 - 44.
constexpr double kAgeMin = 21, kAgeMax = 44, kAgeMean = 30.2;
// Anthropometry by sex: ANSUR II (Gordon et al. 2014, NATICK/TR-15/007), docs/protocol.md.
struct Body {
  double height_mean, height_sd, mass_mean, mass_sd;
};
constexpr Body kMale{1.756, 0.069, 85.5, 14.2};
constexpr Body kFemale{1.629, 0.064, 67.8, 11.2};
// Inter-individual spread of sensory thresholds (log-normal sigma), docs/protocol.md.
constexpr double kThresholdSigma = 0.3;
// Inter-individual spreads (log-normal sigma) of arm stiffness and reaction time, and the
// stiffening of a follower new to robots (co-contraction in unfamiliar dynamics): docs/protocol.md.
constexpr double kStiffnessSigma = 0.15;  // z truncated to +-2: max/min 1.8 (about twofold)
constexpr double kReactionSigma = 0.1;
constexpr double kStiffnessPerRobotLevel = 0.1;

double truncatedNormal(Rng& rng, double mean, double sd, double lo, double hi) {
  for (;;) {
    const double x = mean + sd * rng.normal();
    if (x >= lo && x <= hi) return x;
  }
}

std::string num(double v) { return formatSignificant(v, kCsvDigits); }

/// Levels 1..5 for n people with the study's counts, in a random order.
std::vector<int> levels(const std::vector<int>& counts, int n, Rng& rng) {
  std::vector<int> v;
  const auto k = apportion(counts, n);
  for (std::size_t l = 0; l < k.size(); ++l) v.insert(v.end(), std::size_t(k[l]), int(l) + 1);
  shuffle(v, rng);
  return v;
}

}  // namespace

const std::vector<StudyTrial>& studyTrials() {
  static const std::vector<StudyTrial> trials = {
      {1, 1, "NS"},     {2, 1, "HW"},        {3, 1, "HD"},    {4, 1, "TR"},    {5, 1, "HW+HD"},
      {6, 1, "HW+HD"},  // repeated in the study by mistake, in place of HD+TR (method.md §6)
      {7, 1, "HW+TR"},  {8, 1, "HW+HD+TR"}, {9, 2, "SC"},    {10, 2, "SD"},   {11, 3, "HW+SC"},
      {12, 3, "HD+SC"}, {13, 3, "TR+SC"}};
  return trials;
}

void ResponseModelParams::validate() const {
  auto nonNegative = [](const char* option, double v) {
    requireFinite(option, v);
    if (v < 0) failInput(option, formatNumber(v) + " must be >= 0");
  };
  nonNegative("--acquiescence-sd", acquiescence_sd);
  nonNegative("--scale-use-sd", scale_use_log_sd);
  nonNegative("--rating-noise", noise_sd);
  nonNegative("--expectation-weight", expectation_weight);
  if (expectation_weight > 1)
    failInput("--expectation-weight", formatNumber(expectation_weight) + " must be in [0, 1] (expectation to experience)");
}

std::vector<int> apportion(const std::vector<int>& counts, int n) {
  int total = 0;
  for (int c : counts) total += c;
  std::vector<int> out(counts.size());
  std::vector<std::pair<double, std::size_t>> remainders;
  int given = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double exact = double(counts[i]) * n / total;
    out[i] = int(std::floor(exact));
    given += out[i];
    remainders.push_back({exact - out[i], i});
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; given < n; ++k, ++given) ++out[remainders[k % remainders.size()].second];
  return out;
}

std::vector<Participant> sampleParticipants(int n, std::uint64_t seed, const ResponseModelParams& response) {
  if (n < 1 || n > 10000) failInput("--participants", std::to_string(n) + " must be in [1, 10000]");
  Rng rng(seed * 0x2545F4914F6CDD1DULL + 0x1234567);
  Rng body_rng(seed * 0x2545F4914F6CDD1DULL + 0x89abcdef);
  // A third stream: adding the questionnaire left a seed's other draws as they were.
  Rng style_rng(seed * 0x2545F4914F6CDD1DULL + 0x5eed5ca1);
  const auto dance = levels(kDanceCounts, n, rng), robot = levels(kRobotCounts, n, rng);
  const auto comfort_pre = levels(kComfortPreCounts, n, style_rng);
  // The study does not give the sexes: half and half (odd n: one more male), shuffled.
  std::vector<std::string> sex;
  for (int i = 0; i < n; ++i) sex.push_back(i < n / 2 ? "female" : "male");
  shuffle(sex, rng);
  std::vector<Participant> out;
  const double age_mode = 3 * kAgeMean - kAgeMin - kAgeMax;
  for (int i = 0; i < n; ++i) {
    Participant p;
    p.id = i + 1;
    p.sex = sex[std::size_t(i)];
    p.age = int(std::lround(rng.triangular(kAgeMin, age_mode, kAgeMax)));
    const Body& b = p.sex == "male" ? kMale : kFemale;
    // Truncated to the follower model's valid range (human::HumanParams::validate).
    p.height_m = truncatedNormal(rng, b.height_mean, b.height_sd, 1.2, 2.2);
    p.mass_kg = truncatedNormal(rng, b.mass_mean, b.mass_sd, 30, 200);
    p.dance_experience = dance[std::size_t(i)];
    p.robot_experience = robot[std::size_t(i)];
    p.force_threshold_factor = std::exp(kThresholdSigma * rng.normal());
    p.displacement_threshold_factor = std::exp(kThresholdSigma * rng.normal());
    p.torso_threshold_factor = std::exp(kThresholdSigma * rng.normal());
    // A separate stream, so that adding these left the population's other draws unchanged.
    p.arm_stiffness_scale = std::exp(kStiffnessSigma * truncatedNormal(body_rng, 0, 1, -2, 2)) *
                            (1 + kStiffnessPerRobotLevel * (3 - p.robot_experience));
    p.reaction_time_scale = std::exp(kReactionSigma * body_rng.normal());
    p.style.acquiescence = response.acquiescence_sd * style_rng.normal();
    p.style.scale_use = std::exp(response.scale_use_log_sd * style_rng.normal());
    p.style.noise_sd = response.noise_sd;
    p.comfort_pre = comfort_pre[std::size_t(i)];
    for (int block = 1; block <= kBlocks; ++block) {
      std::vector<int> ids;
      for (const auto& t : studyTrials())
        if (t.block == block) ids.push_back(t.id);
      shuffle(ids, rng);
      p.order.insert(p.order.end(), ids.begin(), ids.end());
    }
    out.push_back(p);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> participantSettings(const Participant& who, const StudyTrial& trial,
                                                                     std::uint64_t seed, int steps_per_trial) {
  const auto position = std::find(who.order.begin(), who.order.end(), trial.id) - who.order.begin();
  const human::PerceptionParams follower;  // the model's population-median thresholds
  const std::uint64_t s = (seed * 1000003ULL + std::uint64_t(who.id) * 101ULL + std::uint64_t(trial.id)) % 2147483647ULL;
  return {{"trial.partner", "human"},
          {"human.height_m", num(who.height_m)},
          {"human.mass_kg", num(who.mass_kg)},
          {"human.sex", who.sex},
          {"human.dance_experience", std::to_string(who.dance_experience)},
          {"human.prior_exposure_steps", std::to_string(position * steps_per_trial)},
          {"human.arm_stiffness_scale", num(who.arm_stiffness_scale)},
          {"human.reaction_time_scale", num(who.reaction_time_scale)},
          {"human.torso_threshold_rad", num(follower.torso.threshold * who.torso_threshold_factor)},
          {"human.force_weber_fraction", num(follower.force_weber_fraction * who.force_threshold_factor)},
          {"human.displacement_threshold_m", num(follower.displacement.threshold * who.displacement_threshold_factor)},
          {"trial.seed", std::to_string(s)}};
}

}  // namespace duet::experiments
