#pragma once
// A trial's metrics (docs/metrics.md has each formula and its source): hand interaction forces,
// ISO/TS 15066 margins (safety), smoothness, legibility channels, balance, and the follower's
// comfort and confidence. They are computed from what a trial produces (TrialResult, plus the
// robot frames recorded with recordFrames) and never from the name of its signal set: every
// channel is measured in every trial. A metric that needs the human follower is absent
// (std::nullopt, JSON null) when the trial has none, never faked.

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "duet/experiments/trial.h"

namespace duet::experiments {

// ---- signal helpers (pure functions on uniformly sampled signals) -------------------------

/// Zero-phase low-pass: a 2nd-order Butterworth run forward and backward (4th-order magnitude,
/// no lag). Edges are padded with the end values. @throws std::invalid_argument unless
/// 0 < cutoff < rate/2.
std::vector<double> lowPassZeroPhase(const std::vector<double>& x, double rate_hz, double cutoff_hz);
/// k-th derivative by repeated central differences (one-sided at the ends).
std::vector<double> derivative(const std::vector<double>& x, double dt, int order = 1);
/// Log dimensionless jerk, velocity form (Balasubramanian et al. 2015):
/// -ln( T^3 / v_peak^2 * integral |d^2v/dt^2|^2 dt ) of a 3-D path sampled every dt over T.
/// Returns nullopt for fewer than 8 samples or a path that does not move.
std::optional<double> logDimensionlessJerk(const std::vector<std::array<double, 3>>& path, double dt);
/// LDLJ of a minimum-jerk point-to-point movement (Flash & Hogan 1985): -ln(720 / 1.875^2).
double minimumJerkLdlj();
/// The integral of squared jerk (m^2/s^5) over a minimum-jerk movement of amplitude A (m) and
/// duration T (s) sampled at rate_hz, at rest for T before and after, seen through
/// lowPassZeroPhase(cutoff_hz) and derivative(3) as a recorded path is: the reference that a
/// hand moving exactly so meets. Without the filter it is 720 A^2 / T^5 (Flash & Hogan 1985).
double calcMinimumJerkSquaredJerk(double A_m, double T_s, double rate_hz, double cutoff_hz);
/// The largest force held for at least `window_s` (max over t of the min over [t, t+window]).
double sustainedForce(const std::vector<double>& force, double dt, double window_s);

/// Cost of torque rate relative to torque, s: effort = mean|tau| + c mean|dtau/dt|. From van der
/// Zee & Kuo 2021 (docs/metrics.md "effort" has the derivation; calcTorqueRateCost repeats it).
constexpr double kTorqueRateCost_s = 2.0;
/// The ratio b/a of the effort model a mean|tau| + b mean|dtau/dt| that fits the net metabolic
/// powers P1, P2 (W) of a sinusoidal torque of amplitude A (N m) at f1, f2 (Hz): mean|tau| =
/// 2A/pi, mean|dtau/dt| = 4Af. s.
double calcTorqueRateCost(double A_Nm, double f1_Hz, double P1_W, double f2_Hz, double P2_W);
/// Hick-Hyman choice reaction time a + b log2(n + 1), s (Hick 1952, Hyman 1953).
double calcChoiceReactionTime(int alternatives, double a_s = 0.2, double b_s_per_bit = 0.15);

// ---- the robot frames the trial files lack --------------------------------------------------

/// World-frame robot hand and sole positions and the base orientation at the sample rate,
/// recorded through TrialParams::on_sample (the trial's timeseries has hands in the base frame).
struct RobotFrames {
  std::vector<double> t;
  std::vector<std::array<SimTK::Vec3, 2>> hand_W, sole_W;  ///< left, right
  std::vector<SimTK::Rotation> R_WB;
};
/// Points p.on_sample at `out` (at p.sample_rate_hz). @throws std::logic_error if
/// p.on_sample is already set (one hook per trial).
void recordFrames(TrialParams& p, RobotFrames& out);

// ---- one trial's metrics --------------------------------------------------------------------

struct HandInteraction {
  double peak_force_N = 0, rms_force_N = 0, peak_force_rate_N_per_s = 0;  ///< every control tick, |f|
  double peak_horizontal_N = 0, rms_horizontal_N = 0;  ///< base frame x-y, sampled
  double peak_vertical_N = 0, rms_vertical_N = 0;      ///< base frame z, sampled
  double sustained_force_N = 0;                        ///< held >= 0.5 s (ISO quasi-static)
};

/// One legibility channel, measured per robot step over [the step's cue onset (its cycle's
/// start without a cue), its lift-off]: the largest change from the window's start.
struct CueChannel {
  bool present = false;   ///< measured on at least one step
  double magnitude = 0;   ///< mean over steps of the largest change (m, Weber ratio, rad, m; words)
  int detected_steps = 0; ///< steps whose change passed the follower model's median threshold
  std::optional<double> agreement;  ///< mean cos(change, step direction), clipped at 0, detected steps
  std::optional<double> lead_s;     ///< mean threshold crossing (speech: onset) -> lift-off
};

/// The comfort terms: x >= 0 a stimulus over the follower's own reference, value 1/(1 + x).
struct ComfortTerm {
  std::optional<double> x;
  std::optional<double> value() const { return x ? std::optional<double>(1 / (1 + *x)) : std::nullopt; }
};
struct ComfortTerms {
  ComfortTerm force, smoothness, effort, work, balance, timing, interruption;
  /// Every term, in the order above (comfort is the mean of the present ones).
  std::array<const ComfortTerm*, 7> all() const {
    return {&force, &smoothness, &effort, &work, &balance, &timing, &interruption};
  }
  std::array<double, 2> hold_force_N{0, 0};      ///< F_hold per hand (left, right), start hold
  std::array<double, 2> stepping_rms_force_N{0, 0};  ///< RMS |f| per hand over the stepping time
  std::optional<double> effort_hold_Nm, effort_stepping_Nm;  ///< E (N m) of the effort model
  std::optional<double> positive_work_per_step_J, step_length_m;
  std::optional<double> max_dcm_error_m;  ///< its own capture-point tracking error (descriptive), m
  std::optional<double> hand_push_dcm_m;  ///< the hands' largest push on its capture point in 0.2 s, m
  std::optional<double> timing_impulse_per_step_Ns;
};

/// The parts of the follower's confidence (docs/metrics.md "confidence").
struct ConfidenceTerms {
  int steps = 0;  ///< robot steps that lifted off (the mean's denominator)
  /// Means over answered steps: the taken step's posterior when the follower decided (the
  /// confidence's r_k), when it committed (landing point fixed), and once the step's evidence
  /// was in (Review: near 1 for every right step the follower saw whole; reported, not used).
  std::optional<double> mean_decided_posterior, mean_commit_posterior, mean_review_posterior, mean_hesitation_s;
  std::optional<double> mean_hesitation_discount;
  /// Mean time from the first percept of a step to its decision (waiting for the leader's
  /// timing included; descriptive), s.
  std::optional<double> mean_wait_s;
  int reviewed_steps = 0, corrected_steps = 0, wrong_steps = 0, missed_steps = 0;
};

struct TrialMetrics {
  std::string signals = "NS";  ///< the label only: nothing below reads it
  std::string partner = "none";
  std::array<HandInteraction, 2> hand;
  double peak_force_N = 0, sustained_force_N = 0;  ///< max over hands
  double iso_margin_quasi_static_N = 0;  ///< 140 N - sustained force (hand, ISO/TS 15066)
  double iso_margin_transient_N = 0;     ///< 280 N - peak force
  std::optional<double> work_on_human_J;
  double robot_hand_jerk_rms_m_s3 = 0;          ///< world frame, both hands, stepping time
  std::optional<double> robot_hand_ldlj;        ///< mean over steps (swing windows)
  std::optional<double> human_hand_jerk_rms_m_s3, human_hand_ldlj;
  /// The follower's hands' squared-jerk integral per step over a minimum-jerk movement of its
  /// own COM across the same window (mean over hands and steps; the smoothness term's ratio).
  std::optional<double> human_hand_jerk_ratio;
  std::optional<double> human_arm_effort_Nm;    ///< RMS over the stepping time of the torque above gravity
  std::optional<double> cue_lead_time_s;        ///< mean over steps of earliest onset -> lift-off
  /// Robot hand (stepping side, base frame), its wrist-force change over its start-hold force,
  /// torso yaw, base (COM) sway over its feet, speech (magnitude: words).
  CueChannel haptic_displacement, haptic_force, visual_torso, visual_sway, audio;
  std::optional<double> cue_direction_agreement;  ///< mean over the directional channels' agreement
  std::optional<double> follower_timing_error_s;
  std::optional<int> follower_wrong_steps;
  std::optional<double> min_feet_distance_m;
  double min_zmp_margin_m = 0;
  bool safety_stop = false, fell = false;
  bool human_fell = false;  ///< the follower fell (always false with the robot alone)
  int robot_steps = 0;
  std::optional<ComfortTerms> comfort_terms;
  std::optional<ConfidenceTerms> confidence_terms;
  std::optional<double> comfort_proxy, confidence_proxy;  ///< in [0, 1]; null without a follower
};

/// @param frames the robot frames recorded with recordFrames (required: world-frame hands).
/// Reads neither p.leading->signals nor r.signals (except to copy the label).
TrialMetrics computeMetrics(const TrialResult& r, const TrialParams& p, const RobotFrames& frames);

/// Deterministic JSON (null for absent metrics), and the same flattened to dotted names.
nlohmann::json toJson(const TrialMetrics& m);
/// Dotted metric names in a fixed order with their values as text ("" when absent).
std::vector<std::pair<std::string, std::string>> flattenMetrics(const nlohmann::json& metrics);

}  // namespace duet::experiments
