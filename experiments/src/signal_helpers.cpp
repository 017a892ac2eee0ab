// Pure functions on uniformly sampled signals (metrics.h "signal helpers").
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "duet/experiments/metrics.h"

namespace duet::experiments {

namespace {

double square(double x) { return x * x; }

}  // namespace

// ---- signal helpers ---------------------------------------------------------------------------

std::vector<double> lowPassZeroPhase(const std::vector<double>& x, double rate_hz, double cutoff_hz) {
  if (!(cutoff_hz > 0 && cutoff_hz < rate_hz / 2))
    throw std::invalid_argument("low-pass cutoff must be in (0, rate/2)");
  if (x.empty()) return x;
  // Bilinear-transform Butterworth biquad.
  const double k = std::tan(M_PI * cutoff_hz / rate_hz), q = 1 / std::sqrt(2.0);
  const double norm = 1 / (1 + k / q + k * k);
  const double b0 = k * k * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (k * k - 1) * norm, a2 = (1 - k / q + k * k) * norm;
  const std::size_t pad = std::size_t(std::ceil(3 * rate_hz / cutoff_hz));
  std::vector<double> y(x.size() + 2 * pad);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = i < pad ? x.front() : i >= pad + x.size() ? x.back() : x[i - pad];
  auto pass = [&](std::vector<double>& v) {
    // Start at rest on the first value (the filter's DC gain is 1).
    double x1 = v[0], x2 = v[0], y1 = v[0], y2 = v[0];
    for (double& s : v) {
      const double out = b0 * s + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1, x1 = s, y2 = y1, y1 = out;
      s = out;
    }
  };
  pass(y);
  std::reverse(y.begin(), y.end());
  pass(y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + long(pad), y.begin() + long(pad + x.size())};
}

std::vector<double> derivative(const std::vector<double>& x, double dt, int order) {
  std::vector<double> d = x;
  for (int k = 0; k < order; ++k) {
    const std::vector<double> v = d;
    const std::size_t n = v.size();
    if (n < 2) return std::vector<double>(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == 0) d[i] = (v[1] - v[0]) / dt;
      else if (i == n - 1) d[i] = (v[n - 1] - v[n - 2]) / dt;
      else d[i] = (v[i + 1] - v[i - 1]) / (2 * dt);
    }
  }
  return d;
}

std::optional<double> logDimensionlessJerk(const std::vector<std::array<double, 3>>& path, double dt) {
  const std::size_t n = path.size();
  if (n < 8) return std::nullopt;
  std::array<std::vector<double>, 3> v, a2;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = path[i][std::size_t(c)];
    v[std::size_t(c)] = derivative(x, dt, 1);
    a2[std::size_t(c)] = derivative(v[std::size_t(c)], dt, 2);
  }
  double v_peak = 0, integral = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v_peak = std::max(v_peak, std::sqrt(square(v[0][i]) + square(v[1][i]) + square(v[2][i])));
    // Trapezoid rule.
    const double w = (i == 0 || i == n - 1) ? 0.5 : 1.0;
    integral += w * dt * (square(a2[0][i]) + square(a2[1][i]) + square(a2[2][i]));
  }
  if (!(v_peak > 1e-9) || !(integral > 0)) return std::nullopt;
  const double T = dt * double(n - 1);
  return -std::log(T * T * T / (v_peak * v_peak) * integral);
}

double calcMinimumJerkSquaredJerk(double A, double T, double rate, double cutoff) {
  const double dt = 1 / rate;
  const long n = std::lround(T / dt);
  std::vector<double> x;
  for (long i = -n; i <= 2 * n; ++i) {
    const double s = std::clamp(double(i) / double(n), 0.0, 1.0);
    x.push_back(A * s * s * s * (10 - 15 * s + 6 * s * s));
  }
  const std::vector<double> j = derivative(lowPassZeroPhase(x, rate, cutoff), dt, 3);
  double integral = 0;  // trapezoid rule over the movement
  for (long i = n; i <= 2 * n; ++i) integral += (i == n || i == 2 * n ? 0.5 : 1.0) * dt * j[std::size_t(i)] * j[std::size_t(i)];
  return integral;
}

double minimumJerkLdlj() { return -std::log(720.0 / (1.875 * 1.875)); }

double sustainedForce(const std::vector<double>& f, double dt, double window_s) {
  const std::size_t w = std::max<std::size_t>(1, std::size_t(std::llround(window_s / dt)) + 1);
  if (f.size() < w) return 0;
  double best = 0;
  for (std::size_t i = 0; i + w <= f.size(); ++i)
    best = std::max(best, *std::min_element(f.begin() + long(i), f.begin() + long(i + w)));
  return best;
}

double calcTorqueRateCost(double A_Nm, double f1_Hz, double P1_W, double f2_Hz, double P2_W) {
  // P = a (2A/pi) + b (4 A f) at both frequencies: the torque term cancels in the difference.
  const double b = (P2_W - P1_W) / (4 * A_Nm * (f2_Hz - f1_Hz));
  const double a = (P1_W - b * 4 * A_Nm * f1_Hz) / (2 * A_Nm / M_PI);
  return b / a;
}

double calcChoiceReactionTime(int alternatives, double a_s, double b_s_per_bit) {
  return a_s + b_s_per_bit * std::log2(double(alternatives) + 1);
}

}  // namespace duet::experiments
