// The configuration key table: name, unit, range, meaning, and the field each key sets.
// Ranges: a key whose value the parameter structs check again before a run (LeadingParams,
// UpperBodyParams, OpenPostureParams, the gait's checks, validateTrialParams) carries that
// check's bound here, so the table says what is accepted; the other bounds are the table's own
// (they bound the models to the regime their sources cover, docs/parameters.md).
#include "config_keys.h"

#include <cmath>
#include <limits>

#include "duet/input_error.h"
#include "duet/io.h"
#include "duet/robot/footsteps.h"

namespace duet::experiments {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string show(double v) { return formatSignificant(v, kConfigDigits); }

/// The interval without the note: "0..0.3", ">= 0", "> 0", "finite".
std::string boundsText(const ConfigKeyInfo& k) {
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  std::string s;
  if (lo && hi)
    s = show(k.min) + ".." + show(k.max);
  else if (lo)
    s = (k.min_exclusive ? "> " : ">= ") + show(k.min);
  else if (hi)
    s = "<= " + show(k.max);
  else
    s = "finite";
  return k.integer ? "integer " + s : s;
}

}  // namespace

std::string ConfigKeyInfo::rangeText() const {
  std::string s;
  if (!choices.empty()) {
    for (const auto& c : choices) s += (s.empty() ? "" : " | ") + c;
  } else {
    s = boundsText(*this);
  }
  return range_note.empty() ? s : s + "; " + range_note;
}

namespace detail {

namespace {

using robot::Vector6d;

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false;
  const char* note = "";
};
Range finite(const char* note = "") { return {-kInf, kInf, false, note}; }
Range atLeast(double lo, const char* note = "") { return {lo, kInf, false, note}; }
Range above(double lo, const char* note = "") { return {lo, kInf, true, note}; }
Range between(double lo, double hi, const char* note = "") { return {lo, hi, false, note}; }

ConfigKeyInfo describe(const char* name, const char* unit, const Range& r, const char* meaning) {
  ConfigKeyInfo i;
  i.key = name;
  i.unit = unit;
  i.min = r.lo;
  i.max = r.hi;
  i.min_exclusive = r.lo_open;
  i.range_note = r.note;
  i.meaning = meaning;
  return i;
}

/// The number in `text` if the key's range holds it. @throws InputError naming the key.
double readNumber(const ConfigKeyInfo& k, const std::string& text) {
  const double x = parseNumber(k.key, text);
  const bool below = k.min_exclusive ? !(x > k.min) : x < k.min;
  if (k.integer && x != std::floor(x))
    throw InputError(k.key + ": '" + text + "' is not an integer (" + boundsText(k) + ")");
  if (below || x > k.max) {
    const bool two_sided = std::isfinite(k.min) && std::isfinite(k.max);
    throw InputError(k.key + ": " + text + (two_sided ? " is outside " : " must be ") + boundsText(k));
  }
  return x;
}

/// A number bound to a double field.
template <class Field>
ConfigKey number(const char* name, const char* unit, Range r, const char* meaning, Field field) {
  ConfigKey k{describe(name, unit, r, meaning), {}, {}};
  k.set = [i = k.info, field](TrialParams& p, const std::string& v) { field(p) = readNumber(i, v); };
  k.get = [field](const TrialParams& p) { return show(field(const_cast<TrialParams&>(p))); };
  return k;
}

/// A whole number bound to an int field.
template <class Field>
ConfigKey integer(const char* name, Range r, const char* meaning, Field field) {
  ConfigKey k{describe(name, "1", r, meaning), {}, {}};
  k.info.integer = true;
  k.set = [i = k.info, field](TrialParams& p, const std::string& v) { field(p) = int(readNumber(i, v)); };
  k.get = [field](const TrialParams& p) { return std::to_string(field(const_cast<TrialParams&>(p))); };
  return k;
}

/// Three entries of a 6-vector gain (forces/linear from 0, moments/angular from 3) set together;
/// UpperBodyParams::validate requires every gain >= 0.
template <class Field>
ConfigKey block(const char* name, const char* unit, const char* meaning, Field field, int first) {
  ConfigKey k{describe(name, unit, atLeast(0), meaning), {}, {}};
  k.set = [i = k.info, field, first](TrialParams& p, const std::string& v) {
    field(p).template segment<3>(first).setConstant(readNumber(i, v));
  };
  k.get = [field, first](const TrialParams& p) { return show(field(const_cast<TrialParams&>(p))[first]); };
  return k;
}

/// A gain on every upper-body joint (>= 0, as UpperBodyParams::validate requires).
template <class Field>
ConfigKey joints(const char* name, const char* unit, const char* meaning, Field field) {
  ConfigKey k{describe(name, unit, atLeast(0), meaning), {}, {}};
  k.set = [i = k.info, field](TrialParams& p, const std::string& v) { field(p).setConstant(readNumber(i, v)); };
  k.get = [field](const TrialParams& p) { return show(field(const_cast<TrialParams&>(p))[0]); };
  return k;
}

/// @throws InputError unless `v` is one of the key's words.
void requireChoice(const ConfigKeyInfo& k, const std::string& v) {
  for (const auto& c : k.choices)
    if (v == c) return;
  std::string list;
  for (std::size_t n = 0; n < k.choices.size(); ++n)
    list += (n == 0 ? "" : n + 1 == k.choices.size() ? " or " : ", ") + k.choices[n];
  throw InputError(k.key + ": '" + v + "' is not " + list);
}

/// A two-word key bound to a flag: the first word sets it.
template <class Field>
ConfigKey flag(const char* name, const char* on, const char* off, const char* meaning, Field field) {
  ConfigKey k{describe(name, "-", finite(), meaning), {}, {}};
  k.info.choices = {on, off};
  k.set = [i = k.info, field](TrialParams& p, const std::string& v) {
    requireChoice(i, v);
    field(p) = v == i.choices[0];
  };
  k.get = [field, on, off](const TrialParams& p) { return std::string(field(const_cast<TrialParams&>(p)) ? on : off); };
  return k;
}

/// A choice among words, set and read by the given functions.
ConfigKey words(const char* name, std::vector<std::string> choices, const char* meaning,
                std::function<void(TrialParams&, const std::string&)> set,
                std::function<std::string(const TrialParams&)> get) {
  ConfigKey k{describe(name, "-", finite(), meaning), {}, std::move(get)};
  k.info.choices = std::move(choices);
  k.set = [i = k.info, set](TrialParams& p, const std::string& v) {
    requireChoice(i, v);
    set(p, v);
  };
  return k;
}

// Field accessors, named once.
#define DUET_FIELD(type, expr) [](TrialParams & p) -> type& { return expr; }
#define DUET_D(expr) DUET_FIELD(double, expr)

std::vector<ConfigKey> makeTable() {
  const double min_step_s = robot::StepLimits{}.min_step_s;  // the gait check's bound
  return {
      // The leading signals (method.md §5) and their timing (§6); LeadingParams::validate's bounds.
      number("signal.f_d", "N", atLeast(0), "HW cue: hand force per component", DUET_D(p.leading->f_d_N)),
      number("signal.delta_d", "m", between(0, 0.3), "HD cue: hand offset per component", DUET_D(p.leading->delta_d_m)),
      number("signal.torso_dq", "rad", between(-1, 1), "TR cue: torso yaw", DUET_D(p.leading->torso_dq_rad)),
      number("safety.deflection_m", "m", above(0), "hand position error that stops the robot (safety stop)",
             DUET_D(p.safety_deflection_m)),
      // The upper-body controller; UpperBodyParams::validate's bounds.
      number("controller.eps_force_N", "N", atLeast(0), "contact threshold on the tared wrist force |f_m|",
             DUET_D(p.controller.eps_force_N)),
      number("controller.eps_moment_Nm", "N m", atLeast(0), "contact threshold on the tared wrist moment |m_m|",
             DUET_D(p.controller.eps_moment_Nm)),
      number("controller.contact_force_N", "N", atLeast(0), "untared wrist force |f| at which a hand counts in n_h",
             DUET_D(p.controller.contact_force_N)),
      number("controller.transition_s", "s", atLeast(0), "t_t: duration of every gain change (0: a step)",
             DUET_D(p.controller.transition_s)),
      number("controller.ft_tare_time_s", "s", atLeast(0, ">= controller.ft_tare_window_s"),
             "the wrist F/T bias is averaged over the window ending at this time", DUET_D(p.controller.ft_tare_time_s)),
      number("controller.ft_tare_window_s", "s", atLeast(0), "length of the F/T tare window (0: no tare)",
             DUET_D(p.controller.ft_tare_window_s)),
      number("controller.ft_lowpass_hz", "Hz", atLeast(0), "cutoff of the low-pass on the wrist wrenches (0: none)",
             DUET_D(p.controller.ft_lowpass_hz)),
      number("controller.gji_min_torso", "1", between(0, 1), "G_J^i diagonal in contact, the torso joints",
             DUET_D(p.controller.gji_min_torso)),
      number("controller.gji_min_other", "1", between(0, 1), "G_J^i diagonal in contact, the 14 arm joints",
             DUET_D(p.controller.gji_min_other)),
      block("controller.G_T_force", "1", "admittance gain G_T, force rows", DUET_FIELD(Vector6d, p.controller.G_T), 0),
      block("controller.G_T_moment", "1", "admittance gain G_T, moment rows", DUET_FIELD(Vector6d, p.controller.G_T), 3),
      block("controller.K_PT_linear", "N/m", "task stiffness K_PT, linear rows", DUET_FIELD(Vector6d, p.controller.K_PT), 0),
      block("controller.K_PT_angular", "N m/rad", "task stiffness K_PT, angular rows",
            DUET_FIELD(Vector6d, p.controller.K_PT), 3),
      block("controller.K_DT_linear", "N s/m", "task damping K_DT, linear rows", DUET_FIELD(Vector6d, p.controller.K_DT), 0),
      block("controller.K_DT_angular", "N m s/rad", "task damping K_DT, angular rows",
            DUET_FIELD(Vector6d, p.controller.K_DT), 3),
      joints("controller.K_PJ", "N m/rad", "joint stiffness K_PJ, every upper-body joint",
             DUET_FIELD(robot::UpperBodyVector, p.controller.K_PJ)),
      joints("controller.K_DJ", "N m s/rad", "joint damping K_DJ, every upper-body joint",
             DUET_FIELD(robot::UpperBodyVector, p.controller.K_DJ)),
      words("timing.mode", {"sequential", "concurrent"},
            "sequential: cue, speech, then the step; concurrent: at the step rate, the cue timing.lead_s ahead",
            [](TrialParams& p, const std::string& v) { p.leading->mode = robot::parseTimingMode(v); },
            [](const TrialParams& p) {
              return std::string(p.leading->mode == robot::TimingMode::Sequential ? "sequential" : "concurrent");
            }),
      number("timing.lead_s", "s", atLeast(0), "concurrent mode: cue onset before lift-off", DUET_D(p.leading->lead_s)),
      number("timing.cue_motion_s", "s", atLeast(0), "sequential mode: how long the cue runs before speech and the step",
             DUET_D(p.leading->cue_motion_s)),
      // The trial and its simulation.
      number("trial.duration_s", "s", above(0), "stepping time; the plan adds its start and end holds",
             DUET_D(p.duration_s)),
      integer("trial.seed", between(0, 2147483647.0), "seed of the follower's sensory noise",  // int's range
              DUET_FIELD(int, p.seed)),
      number("trial.sample_rate_hz", "Hz", between(1, 500), "rate of timeseries.csv", DUET_D(p.sample_rate_hz)),
      number("sim.control_period_s", "s", between(1e-4, 1e-2), "control period (and integration step without substeps)",
             DUET_D(p.sim.control_period_s)),
      integer("sim.substeps", between(1, 100), "integration steps per control period", DUET_FIELD(int, p.sim.substeps)),
      number("sim.servo_bandwidth_rad_s", "rad/s", between(1, 500), "robot joint servos: bandwidth w (docs/parameters.md)",
             DUET_D(p.sim.servo.bandwidth_rad_s)),
      number("sim.servo_damping_ratio", "1", between(0.1, 10), "robot joint servos: damping ratio",
             DUET_D(p.sim.servo.damping_ratio)),
      number("ground.normal_stiffness_N_per_m", "N/m", between(1e3, 1e8), "robot sole contact, per corner: normal stiffness",
             DUET_D(p.sim.ground.normal_stiffness_N_per_m)),
      number("ground.normal_damping_N_s_per_m", "N s/m", between(0, 1e6), "robot sole contact, per corner: normal damping",
             DUET_D(p.sim.ground.normal_damping_N_s_per_m)),
      number("ground.tangential_stiffness_N_per_m", "N/m", between(1e3, 1e8),
             "robot sole contact, per corner: tangential stiffness", DUET_D(p.sim.ground.tangential_stiffness_N_per_m)),
      number("ground.tangential_damping_N_s_per_m", "N s/m", between(0, 1e6),
             "robot sole contact, per corner: tangential damping", DUET_D(p.sim.ground.tangential_damping_N_s_per_m)),
      number("ground.friction_coefficient", "1", between(0, 3), "robot sole friction coefficient",
             DUET_D(p.sim.ground.friction_coefficient)),
      // The robot's walking (the gait's checks) and posture (OpenPostureParams::validate).
      number("walking.step_s", "s", atLeast(min_step_s), "time per step", DUET_D(p.walking.gait.step_s)),
      number("walking.double_support_s", "s", above(0, "< walking.step_s"), "double support of each step, before lift-off",
             DUET_D(p.walking.gait.double_support_s)),
      number("walking.pelvis_height_m", "m", above(0, "within the legs' reach, checked before a run"),
             "robot pelvis height while walking", DUET_D(p.walking.pelvis_height_m)),
      flag("walking.stabilizer", "on", "off", "the robot's walking stabilizer",
           DUET_FIELD(bool, p.walking.stabilizer.enabled)),
      flag("walking.force_difference_control", "on", "off", "the stabilizer's foot force difference control (Kajita 2010)",
           DUET_FIELD(bool, p.walking.stabilizer.force_difference_control)),
      number("posture.hand_height_m", "m", finite("within the arms' reach, checked before a run"),
             "open position: palm height above the ground", DUET_D(p.posture.hand_height_m)),
      number("posture.hand_forward_m", "m", finite("within the arms' reach, checked before a run"),
             "open position: palm in front of the pelvis", DUET_D(p.posture.hand_forward_m)),
      number("posture.hand_lateral_m", "m", atLeast(0), "open position: |y| of each palm", DUET_D(p.posture.hand_lateral_m)),
      number("speech.words_per_minute", "1/min", above(0), "the robot's speaking rate (SC, SD)",
             DUET_D(p.leading->speech.words_per_minute)),
      // The follower (docs/follower.md, docs/parameters.md).
      flag("trial.partner", "human", "none", "human: the simulated follower holds the robot's hands; none: the robot alone",
           DUET_FIELD(bool, p.with_partner)),
      number("human.height_m", "m", between(1.2, 2.2), "follower's stature (de Leva 1996 body)",
             DUET_D(p.partner.body.height_m)),
      number("human.mass_kg", "kg", between(30, 200), "follower's body mass", DUET_D(p.partner.body.mass_kg)),
      words("human.sex", {"female", "male"}, "follower's sex (segment proportions)",
            [](TrialParams& p, const std::string& v) { p.partner.body.sex = human::parseSex(v); },
            [](const TrialParams& p) { return std::string(human::toString(p.partner.body.sex)); }),
      number("human.distance_m", "m", between(0.4, 1.2), "pelvis-to-pelvis distance at the start (closer if the arms cannot reach)",
             DUET_D(p.partner.distance_m)),
      number("human.pelvis_drop_m", "m", between(0, 0.2), "knees bent: pelvis below its straight-leg height",
             DUET_D(p.partner.follower.pelvis_drop_m)),
      number("human.step_height_m", "m", between(0, 0.2), "follower's swing-foot clearance",
             DUET_D(p.partner.follower.balance.step_height_m)),
      number("human.swing_s", "s", between(0.2, 1.5), "follower's single support per step",
             DUET_D(p.partner.follower.balance.swing_s)),
      number("human.weight_shift_s", "s", between(0, 1), "ZMP shift to the stance foot before lift-off",
             DUET_D(p.partner.follower.balance.weight_shift_s)),
      number("human.capture_gain", "1", between(0, 3), "share of the DCM error added to the landing point (0: off)",
             DUET_D(p.partner.follower.capture_gain)),
      number("human.pelvis_tilt_gain", "rad/rad", between(0, 5), "legs' counter-tilt of the pelvis per measured tilt",
             DUET_D(p.partner.follower.pelvis_tilt_gain)),
      number("human.measured_blend_per_s", "1/s", between(0, 1000), "pull of the pendulum state to the measured COM (0: off)",
             DUET_D(p.partner.follower.balance.measured_blend_per_s)),
      number("human.dcm_gain_per_s", "1/s", between(0.1, 50), "follower's DCM error decay rate",
             DUET_D(p.partner.follower.balance.dcm_gain_per_s)),
      integer("human.dance_experience", between(0, 5), "level 1..5 sets familiarity (level - 1) / 4; 0 keeps human.familiarity0",
              DUET_FIELD(int, p.partner.dance_experience)),
      number("human.familiarity0", "1", between(0, 1), "familiarity with the pattern before any step",
             DUET_D(p.partner.follower.perception.familiarity0)),
      number("human.prior_exposure_steps", "1", between(0, 1e6), "steps danced before this trial",
             DUET_D(p.partner.follower.prior_exposure_steps)),
      number("human.arm_stiffness_scale", "1", between(0.1, 10), "scales every trunk and arm stiffness and damping",
             DUET_D(p.partner.arm_stiffness_scale)),
      number("human.reaction_time_scale", "1", between(0.1, 10), "scales every perception channel's reaction delay",
             DUET_D(p.partner.reaction_time_scale)),
      number("human.torso_threshold_rad", "rad", between(1e-6, 1), "detection threshold of the robot's torso yaw",
             DUET_D(p.partner.follower.perception.torso.threshold)),
      number("human.force_weber_fraction", "1", between(0, 1), "hand-force threshold as a share of its baseline",
             DUET_D(p.partner.follower.perception.force_weber_fraction)),
      number("human.displacement_threshold_m", "m", between(1e-6, 0.2), "detection threshold of the hands' spacing change",
             DUET_D(p.partner.follower.perception.displacement.threshold)),
      number("human.spacing_baseline_tau_s", "s", between(0.01, 100), "low-pass the hands' spacing change is measured against",
             DUET_D(p.partner.follower.perception.spacing_baseline_tau_s)),
      flag("human.haptic", "on", "off", "touch: the hands' spacing (off: the ablation)", DUET_FIELD(bool, p.partner.haptic)),
      flag("human.visual", "on", "off", "sight of the robot's torso, sway and feet (off: the ablation)",
           DUET_FIELD(bool, p.partner.visual)),
      flag("human.deliberation", "on", "off",
           "the follower starts a step once its evidence reaches a collapsing bound (off: on the leader's timing, the ablation)",
           DUET_FIELD(bool, p.partner.follower.deliberate)),
      number("human.expected_step_period_s", "s", between(0.2, 10),
             "the leader's step period the follower expects before it has seen two robot steps",
             DUET_D(p.partner.follower.expected_step_period_s)),
      flag("human.audio", "on", "off", "hearing the robot's speech (off: the ablation)", DUET_FIELD(bool, p.partner.audio)),
      // The palm contact between the partners' hands.
      number("hands.stiffness_N_per_m", "N/m", between(1e2, 7.5e4), "palm contact: normal stiffness",
             DUET_D(p.partner.hands.normal_stiffness_N_per_m)),
      number("hands.normal_damping_N_s_per_m", "N s/m", between(0, 1e4), "palm contact: normal damping",
             DUET_D(p.partner.hands.normal_damping_N_s_per_m)),
      number("hands.tangential_stiffness_N_per_m", "N/m", between(1e2, 1e6), "palm contact: tangential stiffness",
             DUET_D(p.partner.hands.tangential_stiffness_N_per_m)),
      number("hands.tangential_damping_N_s_per_m", "N s/m", between(0, 1e4), "palm contact: tangential damping",
             DUET_D(p.partner.hands.tangential_damping_N_s_per_m)),
      number("hands.grip_force_N", "N", between(0, 100), "follower's grip: pull the palms hold, adds friction",
             DUET_D(p.partner.hands.grip_force_N)),
      number("human.impedance_damping_s", "s", between(0, 1), "follower's joint damping = this x stiffness",
             DUET_D(p.partner.follower.impedance.damping_s)),
      number("human.k_wrist", "N m/rad", between(0, 100), "follower's wrist stiffness",
             DUET_D(p.partner.follower.impedance.k_wrist)),
      number("human.k_pronation", "N m/rad", between(0, 100), "follower's forearm pronation stiffness",
             DUET_D(p.partner.follower.impedance.k_pronation)),
      number("human.feet_tangential_stiffness_N_per_m", "N/m", between(1e3, 1e8),
             "follower sole contact, per corner: tangential stiffness",
             DUET_D(p.partner.feet_ground.tangential_stiffness_N_per_m)),
      number("human.feet_normal_damping_N_s_per_m", "N s/m", between(0, 1e6), "follower sole contact, per corner: normal damping",
             DUET_D(p.partner.feet_ground.normal_damping_N_s_per_m)),
      number("human.feet_tangential_damping_N_s_per_m", "N s/m", between(0, 1e6),
             "follower sole contact, per corner: tangential damping",
             DUET_D(p.partner.feet_ground.tangential_damping_N_s_per_m)),
      number("hands.friction", "1", between(0, 3), "palm contact friction coefficient",
             DUET_D(p.partner.hands.friction_coefficient)),
  };
}

#undef DUET_D
#undef DUET_FIELD

}  // namespace

const std::vector<ConfigKey>& configKeyTable() {
  static const std::vector<ConfigKey> table = makeTable();
  return table;
}

}  // namespace detail

}  // namespace duet::experiments
