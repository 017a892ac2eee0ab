// metrics.json: TrialMetrics as deterministic JSON (null for absent metrics, the same keys in
// every trial so that tables of many trials have the same columns), and flattened.
#include "duet/experiments/metrics.h"

#include "duet/input_error.h"
#include "duet/io.h"
#include "json_or_null.h"

namespace duet::experiments {

// ---- JSON ---------------------------------------------------------------------------------------

namespace {

using detail::orNull;

/// Always the same keys, so tables built from many trials have the same columns.
nlohmann::json channelJson(const CueChannel& c) {
  auto v = [&](double x) { return c.present ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"magnitude", v(c.magnitude)},
          {"detected_steps", c.detected_steps},
          {"agreement", orNull(c.agreement)},
          {"lead_s", orNull(c.lead_s)}};
}

nlohmann::json termJson(const ComfortTerm& t) { return {{"x", orNull(t.x)}, {"value", orNull(t.value())}}; }

nlohmann::json comfortJson(const std::optional<ComfortTerms>& c) {
  const ComfortTerms none;
  const ComfortTerms& t = c ? *c : none;
  auto pair = [&](const std::array<double, 2>& v) {
    return c ? nlohmann::json{{"left", v[0]}, {"right", v[1]}}
             : nlohmann::json{{"left", nullptr}, {"right", nullptr}};
  };
  nlohmann::json j;
  j["force"] = termJson(t.force);
  j["force"]["hold_N"] = pair(t.hold_force_N);
  j["force"]["stepping_rms_N"] = pair(t.stepping_rms_force_N);
  j["smoothness"] = termJson(t.smoothness);
  j["effort"] = termJson(t.effort);
  j["effort"]["hold_Nm"] = orNull(t.effort_hold_Nm);
  j["effort"]["stepping_Nm"] = orNull(t.effort_stepping_Nm);
  j["work"] = termJson(t.work);
  j["work"]["positive_per_step_J"] = orNull(t.positive_work_per_step_J);
  j["work"]["step_length_m"] = orNull(t.step_length_m);
  j["balance"] = termJson(t.balance);
  j["balance"]["hand_push_dcm_m"] = orNull(t.hand_push_dcm_m);
  j["balance"]["max_dcm_error_m"] = orNull(t.max_dcm_error_m);
  j["timing"] = termJson(t.timing);
  j["timing"]["impulse_per_step_Ns"] = orNull(t.timing_impulse_per_step_Ns);
  j["interruption"] = termJson(t.interruption);
  return j;
}

nlohmann::json confidenceJson(const std::optional<ConfidenceTerms>& c) {
  auto count = [&](int v) { return c ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const ConfidenceTerms none;
  const ConfidenceTerms& t = c ? *c : none;
  return {{"steps", count(t.steps)},
          {"mean_decided_posterior", orNull(t.mean_decided_posterior)},
          {"mean_commit_posterior", orNull(t.mean_commit_posterior)},
          {"mean_review_posterior", orNull(t.mean_review_posterior)},
          {"mean_hesitation_s", orNull(t.mean_hesitation_s)},
          {"mean_hesitation_discount", orNull(t.mean_hesitation_discount)},
          {"mean_wait_s", orNull(t.mean_wait_s)},
          {"reviewed_steps", count(t.reviewed_steps)},
          {"corrected_steps", count(t.corrected_steps)},
          {"wrong_steps", count(t.wrong_steps)},
          {"missed_steps", count(t.missed_steps)}};
}

/// toJson nests three levels deep; a metrics.json read back (a sweep's point) may be edited
/// by hand, so deeper nesting (which would recurse without bound) and arrays, which toJson
/// never writes, are errors.
constexpr int kMaxMetricsDepth = 16;

void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out,
             int depth = 0) {
  if (depth > kMaxMetricsDepth) throw InputError("metrics: '" + prefix.substr(0, 80) + "...' nests too deep");
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out, depth + 1);
  } else if (j.is_array() || j.is_binary()) {
    throw InputError("metrics: '" + prefix + "' is an array, not a value or a map");
  } else if (j.is_null()) {
    out.emplace_back(prefix, "");
  } else if (j.is_string()) {
    out.emplace_back(prefix, j.get<std::string>());
  } else if (j.is_boolean()) {
    out.emplace_back(prefix, j.get<bool>() ? "1" : "0");
  } else if (j.is_number_integer()) {
    out.emplace_back(prefix, std::to_string(j.get<long long>()));
  } else {
    out.emplace_back(prefix, formatSignificant(j.get<double>(), kCsvDigits));
  }
}

}  // namespace

nlohmann::json toJson(const TrialMetrics& m) {
  nlohmann::json j;
  j["signals"] = m.signals;
  j["partner"] = m.partner;
  const char* side[2] = {"left", "right"};
  for (int h = 0; h < 2; ++h) {
    const auto& x = m.hand[std::size_t(h)];
    j["hand"][side[h]] = {{"peak_force_N", x.peak_force_N},           {"rms_force_N", x.rms_force_N},
                          {"peak_force_rate_N_per_s", x.peak_force_rate_N_per_s},
                          {"peak_horizontal_N", x.peak_horizontal_N}, {"rms_horizontal_N", x.rms_horizontal_N},
                          {"peak_vertical_N", x.peak_vertical_N},     {"rms_vertical_N", x.rms_vertical_N},
                          {"sustained_force_N", x.sustained_force_N}};
  }
  j["peak_force_N"] = m.peak_force_N;
  j["sustained_force_N"] = m.sustained_force_N;
  j["iso_margin_quasi_static_N"] = m.iso_margin_quasi_static_N;
  j["iso_margin_transient_N"] = m.iso_margin_transient_N;
  j["work_on_human_J"] = orNull(m.work_on_human_J);
  j["robot_hand_jerk_rms_m_s3"] = m.robot_hand_jerk_rms_m_s3;
  j["robot_hand_ldlj"] = orNull(m.robot_hand_ldlj);
  j["human_hand_jerk_rms_m_s3"] = orNull(m.human_hand_jerk_rms_m_s3);
  j["human_hand_ldlj"] = orNull(m.human_hand_ldlj);
  j["human_hand_jerk_ratio"] = orNull(m.human_hand_jerk_ratio);
  j["human_arm_effort_Nm"] = orNull(m.human_arm_effort_Nm);
  j["cue_lead_time_s"] = orNull(m.cue_lead_time_s);
  j["cue"]["haptic_displacement"] = channelJson(m.haptic_displacement);
  j["cue"]["haptic_force"] = channelJson(m.haptic_force);
  j["cue"]["visual_torso"] = channelJson(m.visual_torso);
  j["cue"]["visual_sway"] = channelJson(m.visual_sway);
  j["cue"]["audio"] = channelJson(m.audio);
  j["cue_direction_agreement"] = orNull(m.cue_direction_agreement);
  j["follower_timing_error_s"] = orNull(m.follower_timing_error_s);
  j["follower_wrong_steps"] = m.follower_wrong_steps ? nlohmann::json(*m.follower_wrong_steps) : nlohmann::json(nullptr);
  j["min_feet_distance_m"] = orNull(m.min_feet_distance_m);
  j["min_zmp_margin_m"] = m.min_zmp_margin_m;
  j["safety_stop"] = m.safety_stop;
  j["fell"] = m.fell;
  j["human_fell"] = m.human_fell;
  j["robot_steps"] = m.robot_steps;
  j["comfort_proxy"] = orNull(m.comfort_proxy);
  j["confidence_proxy"] = orNull(m.confidence_proxy);
  j["comfort_terms"] = comfortJson(m.comfort_terms);
  j["confidence_terms"] = confidenceJson(m.confidence_terms);
  return j;
}

std::vector<std::pair<std::string, std::string>> flattenMetrics(const nlohmann::json& metrics) {
  std::vector<std::pair<std::string, std::string>> out;
  flatten(metrics, "", out);
  return out;
}

}  // namespace duet::experiments
