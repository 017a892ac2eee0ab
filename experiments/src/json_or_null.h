#pragma once
// An optional number as JSON: the value, or null when absent (trial files write absent
// figures as null, never as a made-up 0). Shared by summary.json and metrics.json.

#include <nlohmann/json.hpp>

#include <optional>

namespace duet::experiments::detail {

inline nlohmann::json orNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace duet::experiments::detail
