// A trial folder's files (docs/outputs.md): summary.json, config.yaml, timeseries.csv,
// columns.json, events.csv, steps.csv, metrics.json.

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "duet/experiments/columns.h"
#include "duet/experiments/config.h"
#include "duet/experiments/provenance.h"
#include "duet/experiments/steps.h"
#include "duet/experiments/trial_folder.h"
#include "duet/experiments/trial.h"
#include "duet/input_error.h"
#include "duet/io.h"
#include "json_or_null.h"

namespace duet::experiments {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kHandNames[2] = {"left", "right"};

json handJson(const HandFigures& h) {
  return {{"peak_force_N", h.peak_force_N},
          {"rms_force_N", h.rms_force_N},
          {"peak_force_rate_N_per_s", h.peak_force_rate_N_per_s}};
}

using detail::orNull;

/// The follower's keys (null without a follower, so that every summary has them).
void addFollowerSummary(json& j, const FollowerFigures& f) {
  auto ifPresent = [&](double v) { return f.present ? json(v) : json(nullptr); };
  j["follower_steps"] = f.steps;
  j["follower_wrong_steps"] = f.wrong_steps;
  j["follower_missed_steps"] = f.missed_steps;
  j["follower_mean_lag_s"] = ifPresent(f.mean_lag_s);
  j["follower_max_abs_lag_s"] = ifPresent(f.max_abs_lag_s);
  j["follower_mean_confidence"] = ifPresent(f.mean_confidence);
  j["human_fell"] = f.fell;
  j["human_fall_time_s"] = orNull(f.fall_time_s);
  j["min_feet_distance_m"] = ifPresent(f.min_feet_distance_m);
  j["human_start_distance_m"] = ifPresent(f.start_distance_m);
  j["work_on_human_J"] = f.present ? f.work_on_human_J : 0.0;
  j["human_rms_arm_effort_Nm"] = ifPresent(f.rms_arm_effort_Nm);
  if (f.present)
    for (int h = 0; h < 2; ++h) j["human_hand"][kHandNames[h]] = handJson(f.hand[h]);
}

/// Whole numbers as the key table writes them ("12", "-3"): no point, no exponent.
bool isIntegerText(const std::string& v) {
  const std::size_t first = !v.empty() && v[0] == '-' ? 1 : 0;
  return v.size() > first && v.find_first_not_of("0123456789", first) == std::string::npos;
}

/// The resolved configuration: integers as integers, other numbers as numbers, words (modes,
/// signals) as text.
json configJson(const TrialParams& p) {
  json config = json::object();
  for (const auto& [key, value] : resolvedConfig(p)) {
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (isIntegerText(value))
      config[key] = std::stoll(value);
    else if (!value.empty() && end == value.c_str() + value.size())
      config[key] = number;
    else
      config[key] = value;
  }
  return config;
}

json summaryJson(const TrialResult& r, const TrialParams& p, const robot::RobotModel* model) {
  json j;
  j["schema_version"] = kOutputSchemaVersion;
  j["provenance"] = provenanceJson(model);
  j["signals"] = r.signals;
  j["duration_s"] = r.duration_s;
  j["seed"] = p.seed;
  j["partner"] = r.follower.present ? "human" : "none";
  j["fell"] = r.fell;
  j["fall_time_s"] = orNull(r.fall_time_s);
  j["safety_stop"] = r.safety_stop;
  j["safety_stop_time_s"] = orNull(r.safety_stop_time_s);
  j["robot_steps"] = r.robot_steps;
  addFollowerSummary(j, r.follower);
  j["comfort_proxy"] = orNull(r.comfort_proxy);
  j["confidence_proxy"] = orNull(r.confidence_proxy);
  j["max_landing_error_m"] = r.max_landing_error_m;
  j["max_landing_yaw_error_rad"] = r.max_landing_yaw_error_rad;
  j["zmp_in_support_fraction"] = r.zmp_in_support_fraction;
  j["min_zmp_margin_m"] = r.min_zmp_margin_m;
  j["max_trunk_tilt_rad"] = r.max_trunk_tilt_rad;
  j["max_stance_slide_m"] = r.max_stance_slide_m;
  j["com_height_m"] = r.com_height_m;
  for (int h = 0; h < 2; ++h) j["hand"][kHandNames[h]] = handJson(r.hand[h]);
  j["cue_lead_time_s"] = r.cue_lead_time_s;
  j["max_hand_error_m"] = r.max_hand_error_m;
  j["config"] = configJson(p);
  j["run"] = {{"wall_time_s", r.wall_time_s}, {"real_time_factor", r.real_time_factor}};
  return j;
}

}  // namespace

void requireWritableOutput(const std::string& dir) {
  std::error_code ec;
  fs::path at = fs::absolute(dir, ec);
  if (ec) throw InputError("--out: '" + dir + "': " + ec.message());
  if (fs::exists(at, ec) && !fs::is_directory(at, ec)) throw InputError("--out: '" + dir + "' is not a directory");
  while (!fs::exists(at, ec) && at.has_parent_path() && at != at.parent_path()) at = at.parent_path();
  if (!fs::is_directory(at, ec))
    throw InputError("--out: '" + dir + "' cannot be created ('" + at.string() + "' is not a directory)");
  std::string probe = (at / ".duet_probe_XXXXXX").string();
  if (!mkdtemp(probe.data())) throw InputError("--out: '" + dir + "' is not writable (in '" + at.string() + "')");
  fs::remove(probe, ec);
}

std::string formatConfigYaml(const TrialParams& p) {
  const auto config = resolvedConfig(p);
  std::map<std::string, std::string> units;
  for (const ConfigKeyInfo& k : configKeyInfo()) units[k.key] = k.unit;
  std::string out =
      "# The configuration this trial ran with: every key, its unit after the value (1: dimensionless,\n"
      "# -: a choice of words; duet config lists ranges and meanings). Reproduce the trial with\n"
      "#   duet trial --signals " + config.at("signals") + " --config config.yaml --out NEW_DIR\n";
  for (const auto& [key, value] : config)
    if (key != "signals") out += key + ": " + value + "  # " + units.at(key) + "\n";
  return out;
}

void writeTrialOutputs(const TrialResult& r, const TrialParams& p, const std::string& dir) {
  writeTrialFolder(r, p, nullptr, nullptr, {}, dir);
}

void writeTrialFolder(const TrialResult& r, const TrialParams& p, const robot::RobotModel* model,
                      const TrialMetrics* metrics, const json& metrics_extra, const std::string& dir) {
  const fs::path d(dir);
  fs::create_directories(d);
  writeFileAtomically(d / "summary.json", summaryJson(r, p, model).dump(2) + "\n");
  writeFileAtomically(d / "config.yaml", formatConfigYaml(p));
  writeFileAtomically(d / "timeseries.csv", formatTimeseriesCsv(r.samples, r.follower.present));
  writeFileAtomically(d / "columns.json", formatColumnsJson(r.follower.present));
  writeFileAtomically(d / "events.csv", formatEventsCsv(r.events));
  writeFileAtomically(d / "steps.csv", formatStepsCsv(calcStepRecords(r)));
  if (!metrics) return;
  json j = metrics_extra.is_object() ? metrics_extra : json::object();
  j["schema_version"] = kOutputSchemaVersion;
  j["metrics"] = toJson(*metrics);
  writeFileAtomically(d / "metrics.json", j.dump(2) + "\n");
}

}  // namespace duet::experiments
