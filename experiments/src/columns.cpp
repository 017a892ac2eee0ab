// columns.json: every table's columns with unit, frame and meaning, from the tables that write them.
#include "duet/experiments/columns.h"

#include <nlohmann/json.hpp>

#include "duet/experiments/provenance.h"

namespace duet::experiments {

namespace {

nlohmann::json toJson(const std::vector<ColumnInfo>& columns) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : columns)
    out.push_back({{"name", c.name}, {"unit", c.unit}, {"frame", c.frame}, {"meaning", c.meaning}});
  return out;
}

}  // namespace

std::string formatColumnsJson(bool with_follower) {
  nlohmann::ordered_json j;
  j["schema_version"] = kOutputSchemaVersion;
  j["files"]["timeseries.csv"] = toJson(timeseriesColumnInfo(with_follower));
  j["files"]["events.csv"] = toJson(eventColumnInfo());
  j["files"]["steps.csv"] = toJson(stepColumnInfo());
  return j.dump(2) + "\n";
}

}  // namespace duet::experiments
