#pragma once
// Trial configuration by dotted keys (docs/configuration.md): one table of keys, used by a
// YAML file (--config), by --set KEY=VALUE, to write the resolved configuration, and to list
// every key with its default, unit, range and meaning (`duet config`, docs/configuration.md).

#include <iosfwd>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "duet/experiments/trial.h"

namespace duet::experiments {

/// The trial's parameters with the study's defaults (a trial always has leading signals).
TrialParams defaultTrialParams();

/// Sets one key from its text value. @throws duet::InputError ("KEY: 'VALUE' ...") for an unknown
/// (or renamed) key, a malformed or non-finite number, or a value out of its range.
void applySetting(TrialParams& p, const std::string& key, const std::string& value);
/// "KEY=VALUE" as given to --set. @throws duet::InputError without '='.
void applySetting(TrialParams& p, const std::string& assignment);
/// A YAML file of nested maps or dotted keys (e.g. `signal: {f_d: 2}` or `signal.f_d: 2`).
/// @throws duet::InputError naming the file and key.
void applyConfigFile(TrialParams& p, const std::string& path);
/// The footstep list of `duet walk --footsteps FILE`: a YAML sequence of maps with `foot`
/// (left | right) and `dx`, `dy` (m, world), `dyaw` (rad), each optional (default 0, left).
/// @throws duet::InputError naming the file and step (FootstepPlan checks feasibility).
std::vector<robot::StepCommand> readFootstepFile(const std::string& path);
/// Every key with its current value, as text (what summary.json's "config" records).
std::map<std::string, std::string> resolvedConfig(const TrialParams& p);
/// The configuration keys in table order.
std::vector<std::string> configKeyNames();

/// What the key table says about one key.
struct ConfigKeyInfo {
  std::string key;
  std::string default_value;  ///< as resolvedConfig writes it for defaultTrialParams()
  /// SI unit ("m", "N", "s", "rad", "Hz", "N/m", ...); "1" dimensionless; "-" a choice of words.
  std::string unit;
  std::vector<std::string> choices;  ///< the words a choice key accepts; empty for a number
  /// A number's accepted interval (infinite: unbounded on that side); the key rejects the rest.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  ///< (min, max] instead of [min, max]
  bool integer = false;        ///< whole numbers only
  std::string range_note;      ///< a further check against another key, done before a run
  std::string meaning;         ///< one line
  /// The range as text: "0..0.3", ">= 0", "> 0", "integer 1..100", "finite", or the choices
  /// joined by " | "; then "; " and range_note if there is one.
  std::string rangeText() const;
};

/// Every key in table order, its default from defaultTrialParams().
std::vector<ConfigKeyInfo> configKeyInfo();

/// Old key names that are errors naming their replacement: (old, new).
std::vector<std::pair<std::string, std::string>> renamedConfigKeys();

enum class ConfigListFormat {
  Text,      ///< aligned columns: key, default, unit, range, meaning
  Json,      ///< an array of {key, default, unit, range or choices, meaning}
  Yaml,      ///< a commented template that --config accepts and that reproduces the defaults
  Markdown,  ///< docs/configuration.md
};
/// Writes the key table (duet config).
void writeConfigKeys(std::ostream& out, ConfigListFormat format);

/// The one way to set up a trial (duet trial, sweep, protocol, render): the defaults, the
/// signals, the YAML file, the --set assignments, then the command's own `extra` (KEY, VALUE)
/// pairs in order, then validateTrialParams. @throws duet::InputError naming the key.
TrialParams buildTrialParams(const std::string& signals, const std::string& config_file,
                             const std::vector<std::string>& sets,
                             const std::vector<std::pair<std::string, std::string>>& extra = {});

}  // namespace duet::experiments
