#include "duet/experiments/config.h"

#include <yaml-cpp/yaml.h>

#include "config_keys.h"
#include "duet/input_error.h"

namespace duet::experiments {

namespace {

using detail::ConfigKey;
using detail::configKeyTable;

/// More settings than a configuration file can mean (the key table has about 120 keys): YAML
/// aliases can repeat a map exponentially often, so flattening stops here instead of hanging.
constexpr std::size_t kMaxSettings = 10000;

void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out, const std::string& path) {
  if (out.size() > kMaxSettings)
    throw InputError(path + ": more than " + std::to_string(kMaxSettings) + " settings (repeated aliases?)");
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) throw InputError(path + ": " + (prefix.empty() ? "a" : prefix + ": a") + " key is not a word");
      const std::string key = kv.first.as<std::string>();
      flatten(kv.second, prefix.empty() ? key : prefix + "." + key, out, path);
    }
  } else if (node.IsScalar()) {
    out.emplace_back(prefix, node.as<std::string>());
  } else {
    throw InputError(path + ": " + prefix + ": expected a value or a map");
  }
}

}  // namespace

TrialParams defaultTrialParams() {
  TrialParams p;
  p.leading = robot::LeadingParams{};
  p.with_partner = true;  // interfaces.md: a trial's partner is the human by default
  return p;
}

std::vector<std::pair<std::string, std::string>> renamedConfigKeys() {
  // cdb2fb8 dropped the second key for the palms' normal stiffness (two names, two ranges,
  // one field); the name kept is the one the README listed.
  return {{"hands.normal_stiffness_N_per_m", "hands.stiffness_N_per_m"}};
}

void applySetting(TrialParams& p, const std::string& key, const std::string& value) {
  if (!p.leading) p.leading = robot::LeadingParams{};
  for (const ConfigKey& k : configKeyTable())
    if (key == k.info.key) {
      k.set(p, value);
      return;
    }
  for (const auto& [old_name, new_name] : renamedConfigKeys())
    if (key == old_name) throw InputError(key + ": renamed to " + new_name);
  throw InputError("unknown configuration key '" + key + "' (duet config lists them)");
}

void applySetting(TrialParams& p, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw InputError("--set: '" + assignment + "' is not KEY=VALUE");
  applySetting(p, assignment.substr(0, eq), assignment.substr(eq + 1));
}

void applyConfigFile(TrialParams& p, const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (doc.IsNull()) return;
  if (!doc.IsMap()) throw InputError(path + ": expected a map of configuration keys");
  std::vector<std::pair<std::string, std::string>> settings;
  flatten(doc, "", settings, path);
  for (const auto& [key, value] : settings) {
    try {
      applySetting(p, key, value);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  }
}

std::vector<std::string> configKeyNames() {
  std::vector<std::string> out;
  for (const ConfigKey& k : configKeyTable()) out.push_back(k.info.key);
  return out;
}

std::vector<ConfigKeyInfo> configKeyInfo() {
  const TrialParams defaults = defaultTrialParams();
  std::vector<ConfigKeyInfo> out;
  for (const ConfigKey& k : configKeyTable()) {
    out.push_back(k.info);
    out.back().default_value = k.get(defaults);
  }
  return out;
}

TrialParams buildTrialParams(const std::string& signals, const std::string& config_file,
                             const std::vector<std::string>& sets,
                             const std::vector<std::pair<std::string, std::string>>& extra) {
  TrialParams p = defaultTrialParams();
  p.leading->signals = robot::SignalSet::parse(signals);
  if (!config_file.empty()) applyConfigFile(p, config_file);
  for (const auto& s : sets) applySetting(p, s);
  for (const auto& [k, v] : extra) applySetting(p, k, v);
  validateTrialParams(p);
  return p;
}

std::map<std::string, std::string> resolvedConfig(const TrialParams& p) {
  TrialParams copy = p;
  if (!copy.leading) copy.leading = robot::LeadingParams{};
  std::map<std::string, std::string> out;
  for (const ConfigKey& k : configKeyTable()) out[k.info.key] = k.get(copy);
  out["signals"] = copy.leading->signals.name();
  return out;
}

}  // namespace duet::experiments
