#pragma once

namespace duet {

/// Gravitational acceleration, m/s^2, along world -z. 9.81 as in Kajita et al. 2003 and
/// jrl-walkgen's published preview gains (the standard 9.80665 differs by 0.03%).
inline constexpr double kGravity = 9.81;

}  // namespace duet
