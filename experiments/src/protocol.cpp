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

/// Runs every trial into DIR/runs/NAME in child processes. @throws InputError or
/// std::runtime_error naming the first trial that failed.
void runTrials(const std::shared_ptr<const robot::RobotModel>& model, const std::vector<Run>& runs,
               const fs::path& dir, int jobs, const std::function<void(int, int, int)>& progress) {
  fs::create_directories(dir / "runs");
  std::vector<std::function<int()>> tasks;
  for (const auto& r : runs)
    tasks.push_back([&model, &r, &dir] {
      runTrialFolder(model, r.params, (dir / "runs" / r.name).string());
      return 0;
    });
  const auto status = runInChildren(tasks, jobs, progress);
  for (std::size_t i = 0; i < status.size(); ++i)
    if (status[i] == 2) throw InputError("trial " + runs[i].name + ": bad input (see above)");
    else if (status[i] != 0) throw std::runtime_error("trial " + runs[i].name + " failed (exit " + std::to_string(status[i]) + ")");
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
          {"base_config", plan.base_config}};
}

}  // namespace

ProtocolResult runProtocol(std::shared_ptr<const robot::RobotModel> model, const ProtocolSpec& spec,
                           const std::function<void(int, int, int)>& progress) {
  spec.response.validate();
  checkProtocolOutput(spec.out);
  ProtocolResult res;
  res.participants = sampleParticipants(spec.participants, spec.seed, spec.response);
  const RunPlan plan = planRuns(spec, res.participants);
  res.runs = int(plan.runs.size());
  const bool written = writeDirectoryAtomically(spec.out, [&](const std::string& tmp_dir) {
    const fs::path tmp(tmp_dir);
    runTrials(model, plan.runs, tmp, spec.jobs, progress);
    res.rows = answerAll(res.participants, plan, readRunOutcomes(tmp, plan.runs), spec, res.sessions);
    res.signals = summariseSignals(res.rows, int(res.participants.size()));
    writeFileAtomically(tmp / "trials.csv", formatTrialsCsv(res.rows));
    writeFileAtomically(tmp / "signals.csv", formatSignalsCsv(res.signals));
    writeFileAtomically(tmp / "participants.csv", formatParticipantsCsv(res.participants, res.sessions));
    writeFileAtomically(tmp / "protocol.json", protocolJson(spec, plan).dump(2) + "\n");
  });
  if (!written) throw InputError("--out: '" + spec.out + "' appeared while the protocol ran");
  return res;
}

}  // namespace duet::experiments
