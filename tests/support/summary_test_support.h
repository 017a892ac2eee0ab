#pragma once
// A trial folder's summary.json without what records the invocation (the command line) and
// the run (wall time, real-time factor): what two runs of the same configuration must share.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/duet_test_support.h"

namespace duet::test {

inline nlohmann::json summaryWithoutInvocation(const std::filesystem::path& folder) {
  nlohmann::json s = nlohmann::json::parse(readText(folder / "summary.json"));
  s.at("provenance").erase("command_line");
  s.erase("run");
  return s;
}

}  // namespace duet::test
