#pragma once
// Trial configuration by dotted keys (shared/spec/interfaces.md): one table of keys, used by a
// YAML file (--config), by --set KEY=VALUE, and to write the resolved configuration.

#include <map>
#include <string>

#include "duet/experiments/walk.h"

namespace duet::experiments {

/// The trial's parameters with the study's defaults (a trial always has leading signals).
WalkParams defaultTrialParams();

/// Sets one key from its text value. @throws duet::InputError ("KEY: 'VALUE' ...") for an unknown
/// key, a malformed or non-finite number, or a value out of its range.
void applySetting(WalkParams& p, const std::string& key, const std::string& value);
/// "KEY=VALUE" as given to --set. @throws duet::InputError without '='.
void applySetting(WalkParams& p, const std::string& assignment);
/// A YAML file of nested maps or dotted keys (e.g. `signal: {f_d: 2}` or `signal.f_d: 2`).
/// @throws duet::InputError naming the file and key.
void applyConfigFile(WalkParams& p, const std::string& path);
/// Every key with its current value, as text (what summary.json's "config" records).
std::map<std::string, std::string> resolvedConfig(const WalkParams& p);

}  // namespace duet::experiments
