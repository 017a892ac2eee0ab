#pragma once
// What each column of a trial folder's tables is (columns.json, docs/outputs.md): its unit,
// frame and meaning. Each file's table lives beside the code that writes its columns
// (timeseries.cpp, trial_events.cpp, steps.cpp); columns.cpp gathers them into columns.json.

#include <string>
#include <vector>

namespace duet::experiments {

/// One column of a CSV table.
struct ColumnInfo {
  std::string name;
  /// SI unit ("m", "N", "s", "rad", "N m", "J"); "1" dimensionless; "-" a word or a count label.
  std::string unit;
  /// The frame a position, force or angle is expressed in: "world" (Ground: x forward at the
  /// start, z up), "base" (the robot's base link), "joint" (an encoder angle); "-" for a scalar.
  std::string frame;
  std::string meaning;  ///< one line
};

/// timeseries.csv's columns in file order (the follower's after the robot's when `with_follower`).
std::vector<ColumnInfo> timeseriesColumnInfo(bool with_follower);
/// events.csv's columns in file order.
std::vector<ColumnInfo> eventColumnInfo();
/// steps.csv's columns in file order.
std::vector<ColumnInfo> stepColumnInfo();

/// columns.json: {"schema_version", "files": {"timeseries.csv": [{name, unit, frame, meaning}],
/// "events.csv": [...], "steps.csv": [...]}}, each list in its file's column order.
std::string formatColumnsJson(bool with_follower);

}  // namespace duet::experiments
