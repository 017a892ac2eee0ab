#pragma once
// The options that duet trial and duet render share with the configuration keys: --partner,
// --duration and --seed override trial.partner, trial.duration_s and trial.seed after --config
// and --set. Unset is std::nullopt (no sentinel value), so every given value is checked.

#include <CLI/CLI.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::cli {

struct TrialKeyOptions {
  std::string partner;              ///< empty: trial.partner from the configuration
  std::optional<double> duration;   ///< s; unset: trial.duration_s from the configuration
  std::optional<long long> seed;    ///< unset: trial.seed from the configuration
};

/// @throws InputError("--duration: V must be > 0") unless `seconds` is finite and > 0.
inline void requirePositiveDuration(double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds))
    failInput("--duration", formatNumber(seconds) + " must be > 0");
}

/// Adds --partner, --duration and --seed, storing into `o` (which outlives the parse).
inline void addTrialKeyOptions(CLI::App* cmd, const std::shared_ptr<TrialKeyOptions>& o) {
  cmd->add_option("--partner", o->partner, "human or none: sets trial.partner");
  cmd->add_option_function<double>(
      "--duration", [o](const double& v) { o->duration = v; }, "trial.duration_s (stepping time, s, > 0)");
  cmd->add_option_function<long long>(
      "--seed", [o](const long long& v) { o->seed = v; }, "trial.seed (integer >= 0)");
}

/// The options as configuration assignments, applied after --config and --set.
/// @throws InputError naming the option for a value it cannot take.
inline std::vector<std::pair<std::string, std::string>> trialKeyOverrides(const TrialKeyOptions& o) {
  if (!o.partner.empty() && o.partner != "none" && o.partner != "human")
    failInput("--partner", "'" + o.partner + "' is not one of human, none");
  std::vector<std::pair<std::string, std::string>> extra;
  if (o.duration) {
    requirePositiveDuration(*o.duration);
    extra.emplace_back("trial.duration_s", formatSignificant(*o.duration, 17));
  }
  if (!o.partner.empty()) extra.emplace_back("trial.partner", o.partner);
  if (o.seed) {
    if (*o.seed < 0 || *o.seed > 2147483647LL)
      failInput("--seed", std::to_string(*o.seed) + " must be an integer in 0..2147483647");
    extra.emplace_back("trial.seed", std::to_string(*o.seed));
  }
  return extra;
}

/// duet trial's live view (render/live_view.h): --visualize and the pace it shows the trial at.
struct VisualizeOptions {
  bool on = false;
  double speed = 1.0;  ///< simulated s per real s; 0: as fast as the simulation runs
};

/// Adds --visualize and --visualize-speed, storing into `o` (which outlives the parse).
inline void addVisualizeOptions(CLI::App* cmd, const std::shared_ptr<VisualizeOptions>& o) {
  cmd->add_flag("--visualize", o->on,
                "show the running trial in Simbody's Visualizer (needs an X display: DISPLAY)");
  cmd->add_option("--visualize-speed", o->speed,
                  "with --visualize: simulated s per real s (1 real time; 0 as fast as it runs)")
      ->capture_default_str();
}

/// @throws InputError("--visualize-speed: V must be >= 0") unless the speed is finite, >= 0.
inline void checkVisualizeOptions(const VisualizeOptions& o) {
  if (!(o.speed >= 0) || !std::isfinite(o.speed))
    failInput("--visualize-speed", formatNumber(o.speed) + " must be >= 0");
}

}  // namespace duet::cli
