#pragma once
// Where a trial folder came from (summary.json "provenance", docs/outputs.md): duet's version
// and commit, Simbody's version, the command line, the robot model file and its SHA-256. No
// clock time and no host name: the same command, configuration and seed write the same files.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "duet/robot/robot.h"

namespace duet::experiments {

/// The version of the trial folder's files (summary.json, columns.json, metrics.json): raised
/// when a key or column changes meaning or is removed. 2: typed events.csv, steps.csv,
/// columns.json, config.yaml, provenance (1 was the untyped folder before).
inline constexpr int kOutputSchemaVersion = 2;

/// What the executable knows of itself and its invocation (set once, by the CLI's main).
struct RunProvenance {
  std::string duet_version;  ///< empty: the library's PROJECT_VERSION
  std::string duet_commit;   ///< `git describe` at configure time; empty: unknown
  std::vector<std::string> command_line;  ///< argv as given
};

/// Sets what every later summary.json records.
void setRunProvenance(RunProvenance p);
const RunProvenance& runProvenance();

/// The SHA-256 of a file's bytes as 64 lowercase hex digits (OpenSSL's EVP digest).
/// @throws duet::InputError naming the file if it cannot be read.
std::string calcFileSha256(const std::filesystem::path& file);

/// summary.json's "provenance": {duet_version, duet_commit, simbody_version, command_line,
/// model: {file, sha256, mass_model}}; `model` null gives a null "model".
nlohmann::json provenanceJson(const robot::RobotModel* model);

}  // namespace duet::experiments
