// The protocol's runs and files (protocol.h): the plan of distinct trials, running them, reading
// each run's outcome back and writing the tables. The answers are questionnaire.cpp's.
#include "duet/experiments/protocol.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "duet/experiments/config.h"
#include "duet/experiments/interrupt.h"
#include "duet/experiments/questionnaire.h"
#include "duet/experiments/sweep.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return formatSignificant(v, kCsvDigits); }

std::string num(const std::optional<double>& v) { return v ? num(*v) : ""; }

/// One distinct trial to simulate, and its folder under runs/.
struct Run {
  std::string name;
  TrialParams params;
};

/// The distinct trials of every (participant, trial): identical configurations are simulated
/// once, since a trial is deterministic given its configuration.
struct RunPlan {
  std::vector<Run> runs;
  std::map<std::pair<int, int>, std::size_t> run_of;  ///< (participant, trial id) -> run
  std::map<std::string, std::string> base_config;      ///< the first run's resolved keys
};

/// The resolved configuration as one string (a compact key for hundreds of participants).
std::string configKey(const TrialParams& p) {
  std::string key;
  for (const auto& [k, v] : resolvedConfig(p)) key += k + '=' + v + '\n';
  return key;
}

RunPlan planRuns(const ProtocolSpec& spec, const std::vector<Participant>& participants) {
  RunPlan plan;
  std::map<std::string, std::size_t> run_of_config;
  const TrialParams base = buildTrialParams("NS", spec.config_file, spec.sets);
  const int steps_per_trial = int(std::lround(base.duration_s / base.walking.gait.step_s));
  for (const auto& who : participants)
    for (const auto& t : studyTrials()) {
      TrialParams p = buildTrialParams(t.signals, spec.config_file, spec.sets,
                                       participantSettings(who, t, spec.seed, steps_per_trial));
      const std::string key = configKey(p);
      auto it = run_of_config.find(key);
      if (it == run_of_config.end()) {
        char name[64];
        std::snprintf(name, sizeof name, "run_%04zu_%s", plan.runs.size(), t.signals.c_str());
        std::string n = name;
        std::replace(n.begin(), n.end(), '+', '-');
        if (plan.runs.empty()) plan.base_config = resolvedConfig(p);
        it = run_of_config.emplace(key, plan.runs.size()).first;
        plan.runs.push_back({n, std::move(p)});
      }
      plan.run_of[{who.id, t.id}] = it->second;
    }
  return plan;
}

/// Runs the shard's unfinished trials into DIR/runs/NAME in child processes, each folder
/// appearing atomically. @throws InputError or RunFailure naming the first trial that failed,
/// after every other has run (each failed trial's child printed its own line); Interrupted.
void runTrials(const std::shared_ptr<const robot::RobotModel>& model, const std::vector<Run>& runs,
               const fs::path& dir, const ProtocolSpec& spec, ProtocolResult& res,
               const std::function<void(int, int, int)>& progress) {
  std::vector<std::function<int()>> tasks;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (spec.merge_only || int(i) % spec.shard.count != spec.shard.index) continue;
    ++res.in_shard;
    const fs::path folder = dir / "runs" / runs[i].name;
    if (fs::exists(folder / "metrics.json")) {
      ++res.skipped;
      continue;
    }
    which.push_back(i);
    tasks.push_back([&model, &r = runs[i], folder] {
      writeDirectoryAtomically(folder.string(), [&](const std::string& tmp) { runTrialFolder(model, r.params, tmp); });
      return 0;
    });
  }
  const auto status = runInChildren(tasks, spec.jobs, progress);
  res.ran = int(std::count(status.begin(), status.end(), 0));
  for (std::size_t k = 0; k < status.size(); ++k) {
    const std::string& name = runs[which[k]].name;
    if (status[k] == 2) throw InputError("trial " + name + ": bad input (see above)");
    if (status[k] != 0) throw RunFailure("trial " + name + " failed (exit " + std::to_string(status[k]) + "; see above)");
  }
}

std::optional<double> optionalNumber(const nlohmann::json& v) {
  return v.is_null() ? std::optional<double>() : std::optional<double>(v.get<double>());
}

/// The outcome from metrics.json's "metrics", by the keys docs/metrics.md keeps stable.
RunOutcome readRunOutcome(const nlohmann::json& j) {
  RunOutcome o;
  o.signals = j.at("signals");
  o.partner = j.at("partner");
  o.peak_force_N = j.at("peak_force_N");
  o.cue_lead_time_s = optionalNumber(j.at("cue_lead_time_s"));
  o.cue_direction_agreement = optionalNumber(j.at("cue_direction_agreement"));
  o.haptic_displacement_m = optionalNumber(j.at("cue").at("haptic_displacement").at("magnitude"));
  o.visual_torso_rad = optionalNumber(j.at("cue").at("visual_torso").at("magnitude"));
  o.safety_stop = j.at("safety_stop");
  o.fell = j.at("fell");
  o.human_fell = j.at("human_fell");
  o.robot_steps = j.at("robot_steps");
  o.comfort_proxy = optionalNumber(j.at("comfort_proxy"));
  o.confidence_proxy = optionalNumber(j.at("confidence_proxy"));
  return o;
}

std::vector<RunOutcome> readRunOutcomes(const fs::path& dir, const std::vector<Run>& runs) {
  std::vector<RunOutcome> out;
  out.reserve(runs.size());
  for (const auto& r : runs) {
    const fs::path file = dir / "runs" / r.name / "metrics.json";
    try {
      std::ifstream in(file);
      out.push_back(readRunOutcome(nlohmann::json::parse(in).at("metrics")));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(file.string() + ": " + e.what());
    }
  }
  return out;
}

/// A trial's latent comfort or confidence: the follower's. @throws std::runtime_error if null.
double latent(const std::optional<double>& v, const char* what, const std::string& run) {
  if (!v) throw std::runtime_error("run " + run + ": metrics.json has no " + what + " (the follower's is needed)");
  return *v;
}

/// Each participant's trials in its order, what it felt, and its answers.
std::vector<TrialRow> answerAll(const std::vector<Participant>& participants, const RunPlan& plan,
                                const std::vector<RunOutcome>& outcomes, const ProtocolSpec& spec,
                                std::vector<SessionAnswers>& sessions) {
  std::vector<TrialRow> rows;
  rows.reserve(participants.size() * studyTrials().size());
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
      row.outcome = outcomes[run];
      row.comfort = latent(row.outcome.comfort_proxy, "comfort_proxy", row.run);
      row.confidence = latent(row.outcome.confidence_proxy, "confidence_proxy", row.run);
      mine.push_back(row);
    }
    drawRatingNoise(who, mine, spec.seed);
    sessions.push_back(answerSession(who, mine, spec.response.expectation_weight));
    rows.insert(rows.end(), mine.begin(), mine.end());
  }
  return rows;
}

std::string formatTrialsCsv(const std::vector<TrialRow>& rows) {
  std::ostringstream out;
  out << "participant,position,trial,block,signals,run,comfort_proxy,confidence_proxy,comfort_rating,"
         "confidence_rating,chosen_best,chosen_worst,abstained_best,abstained_worst,felt_score,"
         "comfort_noise,confidence_noise,peak_force_N,cue_lead_time_s,haptic_displacement_m,"
         "visual_torso_rad,cue_direction_agreement,safety_stop,fell,human_fell\n";
  for (const auto& r : rows) {
    const auto& m = r.outcome;
    out << r.participant << "," << r.position << "," << r.trial.id << "," << r.trial.block << ","
        << csvField(r.trial.signals) << "," << r.run << "," << num(r.comfort) << "," << num(r.confidence) << ","
        << r.comfort_rating << "," << r.confidence_rating << "," << num(r.chosen_best) << ","
        << num(r.chosen_worst) << "," << int(r.abstained_best) << "," << int(r.abstained_worst) << ","
        << num(r.felt) << "," << num(r.comfort_noise) << "," << num(r.confidence_noise) << ","
        << num(m.peak_force_N) << "," << num(m.cue_lead_time_s) << "," << num(m.haptic_displacement_m) << ","
        << num(m.visual_torso_rad) << "," << num(m.cue_direction_agreement) << "," << int(m.safety_stop) << ","
        << int(m.fell) << "," << int(m.human_fell) << "\n";
  }
  return out.str();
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

std::string joined(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

std::string formatParticipantsCsv(const std::vector<Participant>& participants,
                                  const std::vector<SessionAnswers>& sessions) {
  std::ostringstream part;
  part << "participant,sex,age,height_m,mass_kg,dance_experience,robot_experience,"
          "force_threshold_factor,displacement_threshold_factor,torso_threshold_factor,"
          "arm_stiffness_scale,reaction_time_scale,acquiescence,scale_use,rating_noise,"
          "comfort_pre,comfort_post,best_block,worst_block,dance_again,order\n";
  for (std::size_t i = 0; i < participants.size(); ++i) {
    const auto& p = participants[i];
    const auto& s = sessions[i];
    part << p.id << "," << p.sex << "," << p.age << "," << num(p.height_m) << "," << num(p.mass_kg) << ","
         << p.dance_experience << "," << p.robot_experience << "," << num(p.force_threshold_factor) << ","
         << num(p.displacement_threshold_factor) << "," << num(p.torso_threshold_factor) << ","
         << num(p.arm_stiffness_scale) << "," << num(p.reaction_time_scale) << "," << num(p.style.acquiescence)
         << "," << num(p.style.scale_use) << "," << num(p.style.noise_sd) << "," << p.comfort_pre << ","
         << s.comfort_post << "," << joined(s.best_block) << "," << joined(s.worst_block) << ","
         << int(s.dance_again) << "," << joined(p.order) << "\n";
  }
  return part.str();
}

std::vector<std::string> runNames(const RunPlan& plan);

nlohmann::json protocolJson(const ProtocolSpec& spec, const RunPlan& plan) {
  const auto& r = spec.response;
  return {{"participants", spec.participants},
          {"seed", spec.seed},
          {"partner", "human"},
          {"runs", plan.runs.size()},
          {"response_model",
           {{"acquiescence_sd", r.acquiescence_sd},
            {"scale_use_log_sd", r.scale_use_log_sd},
            {"rating_noise_sd", r.noise_sd},
            {"expectation_weight", r.expectation_weight}}},
          {"base_config", plan.base_config},
          {"run_names", runNames(plan)}};
}

std::vector<std::string> runNames(const RunPlan& plan) {
  std::vector<std::string> names;
  for (const auto& r : plan.runs) names.push_back(r.name);
  return names;
}

/// Checks that DIR holds this protocol (or nothing yet) and writes its definition, under DIR's
/// lock. @throws InputError.
void writeDefinition(const ProtocolSpec& spec, const nlohmann::json& definition) {
  const fs::path dir(spec.out), def_path = dir / "protocol.json";
  if (fs::exists(def_path)) {
    nlohmann::json old;
    try {
      old = nlohmann::json::parse(readFile(def_path));
    } catch (const std::exception&) {
      throw InputError("--out: '" + def_path.string() + "' is not a protocol definition");
    }
    if (old != definition)
      throw InputError("--out: '" + spec.out + "' holds a different protocol (" + def_path.string() + ")");
  } else if (!holdsOnlyLocks(spec.out)) {
    throw InputError("--out: '" + spec.out + "' exists and is not a protocol folder");
  } else {
    writeSharedFile(def_path.string(), definition.dump(2) + "\n");
  }
  fs::create_directories(dir / "runs");
}

/// The population, the plan, and the folder prepared and locked. @throws InputError.
struct Prepared {
  ProtocolResult res;
  RunPlan plan;
  std::unique_ptr<FolderLock> lock;
};

Prepared prepare(const ProtocolSpec& spec, FolderLock::Mode mode) {
  spec.response.validate();
  if (spec.jobs < 1) throw InputError("--jobs: must be >= 1");
  if (spec.out.empty()) throw InputError("--out: an output directory is required");
  Prepared p;
  p.res.participants = sampleParticipants(spec.participants, spec.seed, spec.response);
  p.plan = planRuns(spec, p.res.participants);
  p.res.runs = int(p.plan.runs.size());
  for (const auto& r : p.plan.runs) p.res.longest_trial_s = std::max(p.res.longest_trial_s, r.params.duration_s);
  createOutputFolder(spec.out);
  p.lock = std::make_unique<FolderLock>(spec.out, mode, spec.shard);
  writeDefinition(spec, protocolJson(spec, p.plan));
  return p;
}

}  // namespace

ProtocolResult prepareProtocol(const ProtocolSpec& spec) { return prepare(spec, FolderLock::Mode::shared).res; }

ProtocolResult runProtocol(std::shared_ptr<const robot::RobotModel> model, const ProtocolSpec& spec,
                           const std::function<void(int, int, int)>& progress) {
  const InterruptScope interrupts;  // from here a signal unwinds: temporaries removed, lock released
  Prepared p = prepare(spec, spec.merge_only ? FolderLock::Mode::shared : lockModeFor(spec.shard));
  ProtocolResult& res = p.res;
  const fs::path dir(spec.out);
  removeStaleTemporaries(spec.out);  // a killed table write's
  removeStaleTemporaries((dir / "runs").string());  // killed trials' folders
  try {
    runTrials(model, p.plan.runs, dir, spec, res, progress);
  } catch (const Interrupted& e) {
    removeStaleTemporaries((dir / "runs").string());
    int finished = 0;
    for (const auto& r : p.plan.runs) finished += fs::exists(dir / "runs" / r.name / "metrics.json");
    throw Interrupted(e.signal(), std::to_string(finished) + " of " + std::to_string(p.plan.runs.size()) +
                                      " distinct trials finished; run the same command again to resume");
  }
  removeStaleTemporaries((dir / "runs").string());  // a killed run's child may have outlived the first look
  for (const auto& r : p.plan.runs)
    if (!fs::exists(dir / "runs" / r.name / "metrics.json")) res.missing.push_back(r.name);
  if (!res.complete()) return res;  // the tables need every participant's every trial
  throwIfInterrupted();  // a signal after the last trial: the tables are the rerun's
  res.rows = answerAll(res.participants, p.plan, readRunOutcomes(dir, p.plan.runs), spec, res.sessions);
  res.signals = summariseSignals(res.rows, int(res.participants.size()));
  writeSharedFile((dir / "trials.csv").string(), formatTrialsCsv(res.rows));
  writeSharedFile((dir / "signals.csv").string(), formatSignalsCsv(res.signals));
  writeSharedFile((dir / "participants.csv").string(), formatParticipantsCsv(res.participants, res.sessions));
  return res;
}

}  // namespace duet::experiments
