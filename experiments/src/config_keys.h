#pragma once
// The configuration key table (config_keys.cpp): for each key, what it is (ConfigKeyInfo) and
// how to set and read it on a TrialParams. config.cpp applies and resolves keys through it,
// config_listing.cpp lists it.

#include <functional>
#include <string>
#include <vector>

#include "duet/experiments/config.h"

namespace duet::experiments::detail {

struct ConfigKey {
  ConfigKeyInfo info;  ///< default_value left empty: it is read from defaultTrialParams()
  /// Sets the field from text. @throws duet::InputError naming the key (bad text, out of range).
  std::function<void(TrialParams&, const std::string& value)> set;
  std::function<std::string(const TrialParams&)> get;
};

/// Every key, in the order `duet config` lists them.
const std::vector<ConfigKey>& configKeyTable();

}  // namespace duet::experiments::detail
