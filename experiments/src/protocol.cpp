#include "duet/experiments/protocol.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include "duet/experiments/config.h"
#include "duet/experiments/sweep.h"
#include "duet/human/perception.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

// ---- random numbers -----------------------------------------------------------------------------

Rng::Rng(std::uint64_t seed) : state_(seed) {}

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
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

std::string num(const std::optional<double>& v) { return v ? num(*v) : ""; }

}  // namespace

const std::vector<StudyTrial>& studyTrials() {
  static const std::vector<StudyTrial> trials = {
      {1, 1, "NS"},     {2, 1, "HW"},        {3, 1, "HD"},    {4, 1, "TR"},    {5, 1, "HW+HD"},
      {6, 1, "HW+HD"},  // repeated in the study by mistake, in place of HD+TR (method.md §6)
      {7, 1, "HW+TR"},  {8, 1, "HW+HD+TR"}, {9, 2, "SC"},    {10, 2, "SD"},   {11, 3, "HW+SC"},
      {12, 3, "HD+SC"}, {13, 3, "TR+SC"}};
  return trials;
}

Partner parsePartner(const std::string& name) {
  if (name == "none") return Partner::None;
  if (name == "human") return Partner::Human;
  throw InputError("--partner: '" + name + "' is not one of human, none");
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

std::vector<Participant> sampleParticipants(int n, std::uint64_t seed) {
  if (n < 1 || n > 10000) failInput("--participants", std::to_string(n) + " must be in [1, 10000]");
  Rng rng(seed * 0x2545F4914F6CDD1DULL + 0x1234567);
  Rng body_rng(seed * 0x2545F4914F6CDD1DULL + 0x89abcdef);
  auto levels = [&](const std::vector<int>& counts) {
    std::vector<int> v;
    const auto k = apportion(counts, n);
    for (std::size_t l = 0; l < k.size(); ++l) v.insert(v.end(), std::size_t(k[l]), int(l) + 1);
    shuffle(v, rng);
    return v;
  };
  const auto dance = levels(kDanceCounts), robot = levels(kRobotCounts);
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
    for (int block = 1; block <= 3; ++block) {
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

std::vector<std::pair<std::string, std::string>> participantSettings(const Participant& who, Partner partner,
                                                                     const StudyTrial& trial, std::uint64_t seed,
                                                                     int steps_per_trial) {
  // Without a partner the trial is the robot's alone: the same for every participant. Keys the
  // configuration does not have are not set.
  const auto known = resolvedConfig(defaultTrialParams());
  if (partner == Partner::None) {
    if (known.count("trial.partner")) return {{"trial.partner", "none"}};
    return {};
  }
  const auto position = std::find(who.order.begin(), who.order.end(), trial.id) - who.order.begin();
  const human::PerceptionParams follower;  // the model's population-median thresholds
  const std::uint64_t s = (seed * 1000003ULL + std::uint64_t(who.id) * 101ULL + std::uint64_t(trial.id)) % 2147483647ULL;
  const std::vector<std::pair<std::string, std::string>> all = {
      {"trial.partner", "human"},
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
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& kv : all)
    if (known.count(kv.first)) out.push_back(kv);
  return out;
}

int ratingFromProxy(double proxy) { return std::clamp(int(std::lround(1 + 4 * proxy)), 1, 5); }

void chooseBestWorst(std::vector<TrialRow*>& rows) {
  TrialRow* best = nullptr;
  TrialRow* worst = nullptr;
  double best_score = 0, worst_score = 0;
  for (TrialRow* r : rows) {
    const double score = (r->comfort + r->confidence) / 2;
    if (!best || score > best_score) best = r, best_score = score;
    if (!worst || score < worst_score) worst = r, worst_score = score;
  }
  for (TrialRow* r : rows) r->best = r == best, r->worst = r == worst;
}

std::vector<SignalRow> summariseSignals(const std::vector<TrialRow>& rows, int n_participants) {
  // P per study trial, then per signal the mean over its trials (HW+HD runs twice).
  std::map<int, double> p_trial;
  for (const auto& t : studyTrials()) p_trial[t.id] = 3;
  for (const auto& r : rows) p_trial[r.trial.id] += 2.0 / n_participants * ((r.best ? 1 : 0) - (r.worst ? 1 : 0));
  std::vector<SignalRow> out;
  for (const auto& t : studyTrials()) {
    if (std::any_of(out.begin(), out.end(), [&](const SignalRow& s) { return s.signals == t.signals; })) continue;
    SignalRow s;
    s.signals = t.signals;
    std::vector<double> c, f;
    double p = 0;
    for (const auto& u : studyTrials())
      if (u.signals == t.signals) ++s.trials, p += p_trial[u.id];
    s.P = p / s.trials;
    for (const auto& r : rows)
      if (r.trial.signals == t.signals) c.push_back(r.comfort), f.push_back(r.confidence);
    s.ratings = int(c.size());
    auto meanSd = [](const std::vector<double>& v, double& mean, double& sd) {
      mean = 0, sd = 0;
      if (v.empty()) return;
      for (double x : v) mean += x;
      mean /= double(v.size());
      if (v.size() < 2) return;
      for (double x : v) sd += (x - mean) * (x - mean);
      sd = std::sqrt(sd / double(v.size() - 1));
    };
    meanSd(c, s.comfort_mean, s.comfort_sd);
    meanSd(f, s.confidence_mean, s.confidence_sd);
    out.push_back(s);
  }
  return out;
}

namespace {

/// Checks that `out` does not exist and that its parent can take it. @throws InputError naming --out.
void checkProtocolOutput(const std::string& out_dir) {
  if (out_dir.empty()) throw InputError("--out: an output directory is required");
  const fs::path out(out_dir);
  if (fs::exists(out)) throw InputError("--out: '" + out_dir + "' already exists");
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || access(parent.c_str(), W_OK) != 0) throw InputError("--out: cannot create '" + out_dir + "'");
}

/// One distinct trial to simulate, and its folder under runs/.
struct Run {
  std::string name;
  TrialParams params;
};

/// The distinct trials of every (participant, trial): identical configurations (all of them per
/// signal without a partner) are simulated once, since a trial is deterministic given its
/// configuration.
struct RunPlan {
  std::vector<Run> runs;
  std::map<std::pair<int, int>, std::size_t> run_of;  ///< (participant, trial id) -> run
};

RunPlan planRuns(const ProtocolSpec& spec, const std::vector<Participant>& participants) {
  RunPlan plan;
  std::map<std::map<std::string, std::string>, std::size_t> run_of_config;
  const TrialParams base = buildTrialParams("NS", spec.config_file, spec.sets);
  const int steps_per_trial = int(std::lround(base.duration_s / base.walking.gait.step_s));
  for (const auto& who : participants)
    for (const auto& t : studyTrials()) {
      TrialParams p = buildTrialParams(t.signals, spec.config_file, spec.sets,
                                       participantSettings(who, spec.partner, t, spec.seed, steps_per_trial));
      const auto key = resolvedConfig(p);
      auto it = run_of_config.find(key);
      if (it == run_of_config.end()) {
        char name[64];
        std::snprintf(name, sizeof name, "run_%03zu_%s", plan.runs.size(), t.signals.c_str());
        std::string n = name;
        std::replace(n.begin(), n.end(), '+', '-');
        it = run_of_config.emplace(key, plan.runs.size()).first;
        plan.runs.push_back({n, p});
      }
      plan.run_of[{who.id, t.id}] = it->second;
    }
  return plan;
}

/// Runs every trial into DIR/runs/NAME in child processes. @throws InputError or
/// std::runtime_error naming the first trial that failed.
void runTrials(const std::shared_ptr<const robot::RobotModel>& model, const std::vector<Run>& runs,
               const fs::path& dir, int jobs, const std::function<void(int, int, int)>& progress) {
  fs::create_directories(dir / "runs");
  std::vector<std::function<int()>> tasks;
  for (const auto& r : runs)
    tasks.push_back([&, r] {
      runTrialFolder(model, r.params, (dir / "runs" / r.name).string());
      return 0;
    });
  const auto status = runInChildren(tasks, jobs, progress);
  for (std::size_t i = 0; i < status.size(); ++i)
    if (status[i] == 2) throw InputError("trial " + runs[i].name + ": bad input (see above)");
    else if (status[i] != 0) throw std::runtime_error("trial " + runs[i].name + " failed (exit " + std::to_string(status[i]) + ")");
}

/// What the proxies need of a trial's metrics, read back from its metrics.json "metrics"
/// (the child that computed them is gone).
TrialMetrics readMetricsJson(const nlohmann::json& j) {
  TrialMetrics m;
  auto getOpt = [&](const nlohmann::json& v) { return v.is_null() ? std::optional<double>() : std::optional<double>(v.get<double>()); };
  m.signals = j.at("signals");
  m.partner = j.at("partner");
  m.peak_force_N = j.at("peak_force_N");
  m.sustained_force_N = j.at("sustained_force_N");
  m.robot_hand_ldlj = getOpt(j.at("robot_hand_ldlj"));
  m.human_hand_ldlj = getOpt(j.at("human_hand_ldlj"));
  m.human_arm_effort_Nm = getOpt(j.at("human_arm_effort_Nm"));
  m.cue_lead_time_s = getOpt(j.at("cue_lead_time_s"));
  m.cue_direction_agreement = getOpt(j.at("cue_direction_agreement"));
  auto channel = [&](const char* name, CueChannel& c) {
    const auto& v = j.at("cue").at(name);
    c.present = !v.at("magnitude").is_null();
    if (c.present) c.magnitude = v.at("magnitude"), c.agreement = getOpt(v.at("agreement")), c.lead_s = getOpt(v.at("lead_s"));
  };
  channel("haptic_displacement", m.haptic_displacement);
  channel("haptic_force", m.haptic_force);
  channel("visual_torso", m.visual_torso);
  channel("audio", m.audio);
  m.safety_stop = j.at("safety_stop");
  m.fell = j.at("fell");
  m.human_fell = j.at("human_fell");
  m.robot_steps = j.at("robot_steps");
  m.min_zmp_margin_m = j.at("min_zmp_margin_m");
  m.comfort_proxy = getOpt(j.at("comfort_proxy"));
  m.confidence_proxy = getOpt(j.at("confidence_proxy"));
  return m;
}

std::vector<TrialMetrics> readRunMetrics(const fs::path& dir, const std::vector<Run>& runs) {
  std::vector<TrialMetrics> metrics;
  for (const auto& r : runs) {
    std::ifstream in(dir / "runs" / r.name / "metrics.json");
    metrics.push_back(readMetricsJson(nlohmann::json::parse(in).at("metrics")));
  }
  return metrics;
}

/// Each participant: its trials in its order, its proxies and ratings, its choices per block.
std::vector<TrialRow> rateTrials(const std::vector<Participant>& participants, const RunPlan& plan,
                                 const std::vector<TrialMetrics>& metrics) {
  std::vector<TrialRow> rows;
  for (const auto& who : participants) {
    std::vector<TrialRow> mine;
    for (std::size_t k = 0; k < who.order.size(); ++k) {
      const StudyTrial& t = studyTrials()[std::size_t(who.order[k] - 1)];
      const std::size_t run = plan.run_of.at({who.id, t.id});
      TrialRow row;
      row.participant = who.id;
      row.position = int(k) + 1;
      row.trial = t;
      row.run = plan.runs[run].name;
      row.metrics = metrics[run];
      row.comfort = row.metrics.comfort_proxy.value_or(0);
      row.confidence = row.metrics.confidence_proxy.value_or(0);
      row.comfort_rating = ratingFromProxy(row.comfort);
      row.confidence_rating = ratingFromProxy(row.confidence);
      mine.push_back(row);
    }
    for (int block = 1; block <= 3; ++block) {
      std::vector<TrialRow*> in_block;
      for (auto& r : mine)
        if (r.trial.block == block) in_block.push_back(&r);
      chooseBestWorst(in_block);
    }
    rows.insert(rows.end(), mine.begin(), mine.end());
  }
  return rows;
}

std::string formatTrialsCsv(const std::vector<TrialRow>& rows) {
  std::ostringstream trials;
  trials << "participant,position,trial,block,signals,run,comfort_proxy,confidence_proxy,comfort_rating,"
            "confidence_rating,chosen_best,chosen_worst,peak_force_N,cue_lead_time_s,"
            "haptic_displacement_m,visual_torso_rad,cue_direction_agreement,safety_stop,fell,human_fell\n";
  for (const auto& r : rows) {
    const auto& m = r.metrics;
    trials << r.participant << "," << r.position << "," << r.trial.id << "," << r.trial.block << ","
           << csvField(r.trial.signals) << "," << r.run << "," << num(r.comfort) << "," << num(r.confidence)
           << "," << r.comfort_rating << "," << r.confidence_rating << "," << int(r.best) << ","
           << int(r.worst) << "," << num(m.peak_force_N) << "," << num(m.cue_lead_time_s) << ","
           << (m.haptic_displacement.present ? num(m.haptic_displacement.magnitude) : "") << ","
           << (m.visual_torso.present ? num(m.visual_torso.magnitude) : "") << ","
           << num(m.cue_direction_agreement) << "," << int(m.safety_stop) << "," << int(m.fell) << ","
           << int(m.human_fell) << "\n";
  }
  return trials.str();
}

std::string formatSignalsCsv(const std::vector<SignalRow>& signals) {
  std::ostringstream sig;
  sig << "signals,trials,ratings,comfort_mean,comfort_sd,confidence_mean,confidence_sd,P\n";
  for (const auto& s : signals)
    sig << csvField(s.signals) << "," << s.trials << "," << s.ratings << "," << num(s.comfort_mean) << ","
        << num(s.comfort_sd) << "," << num(s.confidence_mean) << "," << num(s.confidence_sd) << "," << num(s.P)
        << "\n";
  return sig.str();
}

std::string formatParticipantsCsv(const std::vector<Participant>& participants) {
  std::ostringstream part;
  part << "participant,sex,age,height_m,mass_kg,dance_experience,robot_experience,"
          "force_threshold_factor,displacement_threshold_factor,torso_threshold_factor,"
          "arm_stiffness_scale,reaction_time_scale,order\n";
  for (const auto& p : participants) {
    std::string order;
    for (int id : p.order) order += (order.empty() ? "" : " ") + std::to_string(id);
    part << p.id << "," << p.sex << "," << p.age << "," << num(p.height_m) << "," << num(p.mass_kg) << ","
         << p.dance_experience << "," << p.robot_experience << "," << num(p.force_threshold_factor) << ","
         << num(p.displacement_threshold_factor) << "," << num(p.torso_threshold_factor) << ","
         << num(p.arm_stiffness_scale) << "," << num(p.reaction_time_scale) << "," << order << "\n";
  }
  return part.str();
}

}  // namespace

ProtocolResult runProtocol(std::shared_ptr<const robot::RobotModel> model, const ProtocolSpec& spec,
                           const std::function<void(int, int, int)>& progress) {
  checkProtocolOutput(spec.out);
  ProtocolResult res;
  res.participants = sampleParticipants(spec.participants, spec.seed);
  const RunPlan plan = planRuns(spec, res.participants);
  res.runs = int(plan.runs.size());
  const bool written = writeDirectoryAtomically(spec.out, [&](const std::string& tmp_dir) {
    const fs::path tmp(tmp_dir);
    runTrials(model, plan.runs, tmp, spec.jobs, progress);
    res.rows = rateTrials(res.participants, plan, readRunMetrics(tmp, plan.runs));
    res.signals = summariseSignals(res.rows, int(res.participants.size()));
    writeFileAtomically(tmp / "trials.csv", formatTrialsCsv(res.rows));
    writeFileAtomically(tmp / "signals.csv", formatSignalsCsv(res.signals));
    writeFileAtomically(tmp / "participants.csv", formatParticipantsCsv(res.participants));
    const nlohmann::json info = {{"participants", spec.participants}, {"seed", spec.seed},
                                 {"partner", spec.partner == Partner::Human ? "human" : "none"},
                                 {"runs", res.runs}, {"base_config", resolvedConfig(plan.runs.front().params)}};
    writeFileAtomically(tmp / "protocol.json", info.dump(2) + "\n");
  });
  if (!written) throw InputError("--out: '" + spec.out + "' appeared while the protocol ran");
  return res;
}

}  // namespace duet::experiments
