// ZMP preview control (Kajita 2003, integral-action form): gains against jrl-walkgen's published
// table and against the 60-digit [calc] values of notes_walking_simbody.md §1, the Riccati
// residual, the doubling solver's behaviour, input validation, and the closed-loop step response
// of the cart-table model.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "duet/robot/preview_control.h"

// Defined in robot/src/preview_control.cpp, not in the public header: the doubling (SDA) DARE
// solver with an explicit iteration cap and the number of iterations it took.
namespace duet::robot::detail {
Eigen::Matrix4d solveDareSda(const Eigen::Matrix4d& A, const Eigen::Vector4d& B,
                             const Eigen::Matrix4d& Q, double r, int max_iterations,
                             int* iterations_out);
}

namespace {

using duet::robot::calcPreviewGains;
using duet::robot::PreviewAxis;
using duet::robot::PreviewGains;
using duet::robot::PreviewParams;

/// |actual - expected| <= tol * |expected|.
::testing::AssertionResult relNear(double actual, double expected, double tol) {
  const double err = std::abs(actual - expected);
  if (err <= tol * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": relative error "
         << err / std::abs(expected) << " > " << tol;
}

double Gd(const PreviewGains& g, int j) { return g.G_d.at(static_cast<std::size_t>(j - 1)); }

// z_c 0.814, T 5 ms, 1, 0, 1e-6, 320; the finite-horizon law the oracles were computed with.
PreviewParams kajita() {
  PreviewParams p;
  p.tail_correction = false;
  return p;
}

PreviewParams zc080() {
  PreviewParams p = kajita();
  p.com_height_m = 0.80;
  return p;
}

PreviewParams zc080ms1() {
  PreviewParams p = kajita();
  p.com_height_m = 0.80;
  p.period_s = 0.001;
  p.preview_steps = 1600;
  return p;
}

/// The augmented system of the notes, rebuilt here independently of the implementation.
struct Augmented {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d B = Eigen::Vector4d::Zero();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  double r = 0;
};

Augmented augmented(const PreviewParams& p) {
  const double T = p.period_s;
  Eigen::Matrix3d A;
  A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
  const Eigen::Vector3d B(T * T * T / 6, T * T / 2, T);
  const Eigen::RowVector3d C(1, 0, -p.com_height_m / p.gravity);
  Augmented s;
  s.A(0, 0) = 1;
  s.A.block<1, 3>(0, 1) = C * A;
  s.A.block<3, 3>(1, 1) = A;
  s.B(0) = C.dot(B);
  s.B.tail<3>() = B;
  s.Q(0, 0) = p.q_e;
  s.Q.block<3, 3>(1, 1) = p.q_x * Eigen::Matrix3d::Identity();
  s.r = p.r;
  return s;
}

// ---- 1. Gains: jrl-walkgen's published table and the [calc] values -------------------------

// jrl-walkgen src/data/PreviewControlParameters.ini (z_c 0.814, T 5 ms, Q 1, R 1e-6, 1.6 s),
// Ks = G_I, Kx = G_x, F(j) = -G_d(j). The brief's values, to relative 1e-4.
TEST(PreviewGains, MatchJrlWalkgenTable) {
  const PreviewGains g = calcPreviewGains(kajita());
  ASSERT_EQ(g.G_d.size(), 320u);
  constexpr double tol = 1e-4;
  EXPECT_TRUE(relNear(g.G_I, 618.7016, tol));
  EXPECT_TRUE(relNear(g.G_x(0), 72719.44, tol));
  EXPECT_TRUE(relNear(g.G_x(1), 21549.60, tol));
  EXPECT_TRUE(relNear(g.G_x(2), 177.0127, tol));
  EXPECT_TRUE(relNear(Gd(g, 1), -618.70, tol));
  EXPECT_TRUE(relNear(Gd(g, 2), -777.51, tol));
  EXPECT_TRUE(relNear(Gd(g, 3), -952.26, tol));
  EXPECT_TRUE(relNear(Gd(g, 100), -229.02, tol));
  EXPECT_TRUE(relNear(Gd(g, 320), -5.0282, tol));
  // Every number the file prints, to half a unit of its last printed digit (the file rounds
  // to 5 significant digits, so that is the strongest claim it supports).
  EXPECT_NEAR(g.G_I, 618.7, 0.05);
  EXPECT_NEAR(g.G_x(0), 72719, 0.5);
  EXPECT_NEAR(g.G_x(1), 21550, 0.5);
  EXPECT_NEAR(g.G_x(2), 177.01, 0.005);
  const struct { int j; double F, half_ulp; } file[] = {
      {1, 618.7, 0.05},    {2, 777.51, 0.005},  {3, 952.26, 0.005},   {4, 1082.3, 0.05},
      {5, 1155.3, 0.05},   {6, 1181.4, 0.05},   {7, 1177, 0.5},       {8, 1156.5, 0.05},
      {9, 1130.1, 0.05},   {10, 1103.3, 0.05},  {20, 918.24, 0.005},  {40, 648.9, 0.05},
      {100, 229.02, 0.005}, {200, 40.367, 5e-4}, {320, 5.0282, 5e-5}};
  for (const auto& f : file) EXPECT_NEAR(Gd(g, f.j), -f.F, f.half_ulp) << "F(" << f.j << ")";
}

// The notes' [calc] values (mpmath, 60 digits). Relative 1e-6, except where the notes print
// fewer digits than that: then half a unit of the last printed digit (e.g. G_d(200) = -40.367
// carries only 5 significant digits, its rounding alone is up to 1.2e-5 relative).
::testing::AssertionResult printedNear(double actual, double printed, double half_ulp) {
  return relNear(actual, printed, std::max(1e-6, half_ulp / std::abs(printed)));
}

TEST(PreviewGains, MatchPreciseCalcZc0814) {
  const PreviewGains g = calcPreviewGains(kajita());
  EXPECT_TRUE(relNear(g.G_I, 618.7016238, 1e-6));
  EXPECT_TRUE(relNear(g.G_x(0), 72719.43894, 1e-6));
  EXPECT_TRUE(relNear(g.G_x(1), 21549.59770, 1e-6));
  EXPECT_TRUE(relNear(g.G_x(2), 177.0126567, 1e-6));
  const double first12[] = {-618.7016, -777.5073, -952.2613, -1082.277, -1155.280, -1181.389,
                            -1176.951, -1156.510, -1130.098, -1103.335, -1078.624, -1056.464};
  for (int j = 1; j <= 12; ++j) {
    const double v = first12[j - 1];
    const double half_ulp = std::abs(v) < 1000 ? 5e-5 : 5e-4;
    EXPECT_TRUE(printedNear(Gd(g, j), v, half_ulp)) << "G_d(" << j << ")";
  }
  const struct { int j; double v, half_ulp; } sel[] = {
      {20, -918.238, 5e-4},  {40, -648.903, 5e-4},  {60, -458.575, 5e-4},  {80, -324.072, 5e-4},
      {100, -229.020, 5e-4}, {120, -161.847, 5e-4}, {140, -114.376, 5e-4}, {160, -80.829, 5e-4},
      {180, -57.121, 5e-4},  {200, -40.367, 5e-4},  {240, -20.160, 5e-4},  {280, -10.068, 5e-4},
      {300, -7.115, 5e-4},   {320, -5.02822, 5e-6}};
  for (const auto& s : sel) EXPECT_TRUE(printedNear(Gd(g, s.j), s.v, s.half_ulp)) << s.j;
  double sum = 0;
  for (double v : g.G_d) sum += v;
  EXPECT_TRUE(relNear(sum, -72432.267, 1e-6));
  // The truncated tail: G_x[0] + sum G_d = 287.2 (0.4 % of G_x[0]) for N_L = 320.
  EXPECT_NEAR(g.G_x(0) + sum, 287.2, 0.05);

  // P~, upper triangle row-major, printed to 10 significant digits: relative 1e-7.
  const double P_upper[] = {117.5355553, 6848.535607, 1990.344592, 5.071066239, 406877.5175,
                            118273.2937, 308.531799,  34380.58594, 89.76857901, 0.2585384297};
  int n = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j) {
      EXPECT_TRUE(relNear(g.P(i, j), P_upper[n++], 1e-7)) << "P(" << i << "," << j << ")";
      EXPECT_EQ(g.P(i, j), g.P(j, i));  // the solver keeps P exactly symmetric
    }
}

// ---- 2. A second oracle: other z_c and period ----------------------------------------------

TEST(PreviewGains, MatchCalcZc080) {
  const PreviewGains g = calcPreviewGains(zc080());
  constexpr double tol = 1e-5;
  EXPECT_TRUE(relNear(g.G_I, 621.1641728, tol));
  EXPECT_TRUE(relNear(g.G_x(0), 72401.93684, tol));
  EXPECT_TRUE(relNear(g.G_x(1), 21278.64975, tol));
  EXPECT_TRUE(relNear(g.G_x(2), 175.7259637, tol));
  const double first6[] = {-621.1642, -778.4833, -952.6100, -1083.160, -1157.329, -1184.626};
  for (int j = 1; j <= 6; ++j) EXPECT_TRUE(relNear(Gd(g, j), first6[j - 1], tol)) << j;
  EXPECT_TRUE(relNear(Gd(g, 100), -226.648, tol));
  EXPECT_TRUE(relNear(Gd(g, 200), -39.3496, tol));
  EXPECT_TRUE(relNear(Gd(g, 320), -4.81332, tol));
  double sum = 0;
  for (double v : g.G_d) sum += v;
  EXPECT_TRUE(relNear(sum, -72129.433, tol));
}

// T = 1 ms is the worse-conditioned case (B~ ~ T, so G0 = B~ B~'/R is smaller and A~ closer
// to the identity); the notes print 7-8 significant digits.
TEST(PreviewGains, MatchCalcZc080Period1ms) {
  const PreviewGains g = calcPreviewGains(zc080ms1());
  ASSERT_EQ(g.G_d.size(), 1600u);
  constexpr double tol = 1e-5;
  EXPECT_TRUE(relNear(g.G_I, 813.7567, tol));
  EXPECT_TRUE(relNear(g.G_x(0), 468837.95, tol));
  EXPECT_TRUE(relNear(g.G_x(1), 135292.61, tol));
  EXPECT_TRUE(relNear(g.G_x(2), 405.368, tol));
  EXPECT_DOUBLE_EQ(Gd(g, 1), -g.G_I);
}

// With an (effectively) infinite horizon G_x[0] + sum_j G_d(j) = 0 exactly: that is the
// zero-drift condition, and it checks the preview recursion independently of any oracle.
// G_d decays by about 1.7 % per step, so after 2000 steps the tail is ~1e-12.
TEST(PreviewGains, LongHorizonSumCancelsPositionGain) {
  PreviewParams p = kajita();
  p.preview_steps = 2000;
  const PreviewGains g = calcPreviewGains(p);
  double sum = 0;
  for (double v : g.G_d) sum += v;
  EXPECT_NEAR(g.G_x(0) + sum, 0.0, 1e-6 * g.G_x(0));
}

// ---- 3. Riccati residual ------------------------------------------------------------------

TEST(PreviewGains, RiccatiResidualAndStability) {
  for (const PreviewParams& p : {kajita(), zc080(), zc080ms1()}) {
    const PreviewGains g = calcPreviewGains(p);
    const Augmented s = augmented(p);
    const Eigen::Matrix4d& P = g.P;
    const double S = s.r + s.B.dot(P * s.B);
    const Eigen::RowVector4d BtPA = s.B.transpose() * P * s.A;
    const Eigen::Matrix4d rhs =
        s.A.transpose() * P * s.A - BtPA.transpose() * BtPA / S + s.Q;
    const double residual = (P - rhs).norm() / P.norm();
    std::cout << "[ residual ] z_c " << p.com_height_m << " T " << p.period_s
              << ": ||P - Ric(P)|| / ||P|| = " << residual << "\n";
    EXPECT_LT(residual, 1e-9);
    // P is the stabilising solution: symmetric positive definite here (Cholesky succeeds),
    // and the closed loop A~ - B~ [G_I G_x] is stable: its powers die out (||Ac^n|| -> 0
    // implies spectral radius < 1). Pole moduli are 0.630 (x2), 0.983 (x2) at 5 ms and 0.817,
    // 0.9965 at 1 ms, so ||Ac^16384|| is ~1e-25 even in the slow case (Ac^4096 only 4e-4).
    // (Eigen's eigen-solvers would do, but trip GCC's -Wmaybe-uninitialized inside Eigen.)
    EXPECT_EQ(Eigen::LLT<Eigen::Matrix4d>(P).info(), Eigen::Success);
    Eigen::RowVector4d K;
    K << g.G_I, g.G_x;
    Eigen::Matrix4d Ac_pow = s.A - s.B * K;
    for (int i = 0; i < 14; ++i) Ac_pow = (Ac_pow * Ac_pow).eval();  // Ac^16384
    EXPECT_LT(Ac_pow.norm(), 1e-6);
  }
}

// ---- 5. The doubling solver and input validation ------------------------------------------

TEST(PreviewSolver, ConvergedResultDoesNotDependOnCap) {
  for (const PreviewParams& p : {kajita(), zc080ms1()}) {
    const Augmented s = augmented(p);
    int its = 0;
    const Eigen::Matrix4d P60 = duet::robot::detail::solveDareSda(s.A, s.B, s.Q, s.r, 60, &its);
    std::cout << "[ SDA      ] z_c " << p.com_height_m << " T " << p.period_s << ": converged in "
              << its << " iterations\n";
    EXPECT_GT(its, 3);
    EXPECT_LT(its, 40);
    // Stopping is decided by the iterate alone: a cap of exactly `its`, or a much larger cap,
    // gives bit-identical P; one fewer iteration than needed throws.
    int its2 = 0, its3 = 0;
    EXPECT_EQ(duet::robot::detail::solveDareSda(s.A, s.B, s.Q, s.r, its, &its2), P60);
    EXPECT_EQ(duet::robot::detail::solveDareSda(s.A, s.B, s.Q, s.r, 1000, &its3), P60);
    EXPECT_EQ(its2, its);
    EXPECT_EQ(its3, its);
    EXPECT_THROW(duet::robot::detail::solveDareSda(s.A, s.B, s.Q, s.r, its - 1, nullptr),
                 std::runtime_error);
    // The public function uses the same solver.
    EXPECT_EQ(calcPreviewGains(p).P, P60);
  }
}

TEST(PreviewSolver, Deterministic) {
  const PreviewGains a = calcPreviewGains(kajita());
  const PreviewGains b = calcPreviewGains(kajita());
  EXPECT_EQ(a.G_I, b.G_I);
  EXPECT_EQ(a.G_x, b.G_x);
  EXPECT_EQ(a.G_d, b.G_d);
  EXPECT_EQ(a.P, b.P);
}

// Nonsensical parameters throw (duet::InputError, a std::runtime_error).
TEST(PreviewSolver, RejectsNonsenseParams) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](auto mutate) {
    PreviewParams p;
    mutate(p);
    return p;
  };
  const std::vector<PreviewParams> bad = {
      with([](PreviewParams& p) { p.period_s = 0; }),
      with([](PreviewParams& p) { p.period_s = -0.005; }),
      with([&](PreviewParams& p) { p.period_s = nan; }),
      with([](PreviewParams& p) { p.com_height_m = 0; }),
      with([](PreviewParams& p) { p.com_height_m = -0.8; }),
      with([&](PreviewParams& p) { p.com_height_m = inf; }),
      with([](PreviewParams& p) { p.gravity = 0; }),
      with([](PreviewParams& p) { p.r = 0; }),
      with([](PreviewParams& p) { p.q_e = 0; }),  // integrated-error mode undetectable
      with([](PreviewParams& p) { p.q_x = -1; }),
      with([](PreviewParams& p) { p.preview_steps = 0; }),
  };
  for (std::size_t i = 0; i < bad.size(); ++i)
    EXPECT_THROW(calcPreviewGains(bad[i]), std::runtime_error) << "case " << i;

  // Gains computed for another horizon do not fit the axis.
  const PreviewGains g = calcPreviewGains(kajita());
  PreviewParams other = kajita();
  other.preview_steps = 100;
  EXPECT_THROW(PreviewAxis(other, g, 0.0), std::runtime_error);
}

// ---- 4. Closed loop on the cart-table model -------------------------------------------------
//
// Time convention, found against the oracle: the axis starts at x(0) = [c0, 0, 0] at t = 0;
// the k-th call to step() is given p_ref_now = p_ref(kT) and p_ref_future[j-1] = p_ref((k+j)T),
// and afterwards state() / zmp() are x(k+1), p(k+1) at t = (k+1)T. The step reference is
// p_ref(kT) = 0.1 for k >= 400 (t >= 2.0 s, the sample at 2.0 already on the new value). With
// this, every oracle number matches to the 6 digits printed. Shifting the reference by one
// sample (step at k >= 401) moves c(2.0) to 0.049565, i.e. 0.85 mm off: the brief's 1 mm
// tolerance could not tell the conventions apart, so the COM is checked to 1e-6 m (the notes
// print 6 decimals) and the ZMP extremes to 1e-5 m at their exact sample.

struct Trace {
  std::vector<double> c, zmp;  // [k] = value at t = kT
};

Trace runStep(const PreviewParams& p, const PreviewGains& g, int step_k, int n_steps) {
  auto ref = [&](int k) { return k >= step_k ? 0.1 : 0.0; };
  PreviewAxis axis(p, g, 0.0);
  Trace tr;
  tr.c.push_back(axis.state()(0));
  tr.zmp.push_back(axis.zmp());
  std::vector<double> future(static_cast<std::size_t>(p.preview_steps));
  for (int k = 0; k < n_steps; ++k) {
    for (int j = 1; j <= p.preview_steps; ++j) future[static_cast<std::size_t>(j - 1)] = ref(k + j);
    axis.step(ref(k), future);
    tr.c.push_back(axis.state()(0));
    tr.zmp.push_back(axis.zmp());
  }
  return tr;
}

TEST(PreviewAxis, StepResponseMatchesOracle) {
  const PreviewParams p = kajita();
  const PreviewGains g = calcPreviewGains(p);
  const Trace tr = runStep(p, g, 400, 1200);  // 6 s
  const struct { int k; double c; } com[] = {{200, 0.001435}, {380, 0.035630}, {400, 0.050416},
                                             {420, 0.064963}, {500, 0.091261}, {600, 0.098460},
                                             {800, 0.099952}};
  for (const auto& o : com)
    EXPECT_NEAR(tr.c[static_cast<std::size_t>(o.k)], o.c, 1e-6) << "t = " << o.k * p.period_s;
  std::cout << "[ closed   ] c(1.0) " << tr.c[200] << " c(2.0) " << tr.c[400] << " c(2.5) "
            << tr.c[500] << " c(3.0) " << tr.c[600] << " c(4.0) " << tr.c[800] << "\n";

  // ZMP undershoot before the step and overshoot after it.
  std::size_t kmin = 0, kmax = 0;
  for (std::size_t k = 0; k < tr.zmp.size(); ++k) {
    if (tr.zmp[k] < tr.zmp[kmin]) kmin = k;
    if (tr.zmp[k] > tr.zmp[kmax]) kmax = k;
  }
  std::cout << "[ closed   ] ZMP min " << tr.zmp[kmin] << " at t " << kmin * p.period_s
            << ", max " << tr.zmp[kmax] << " at t " << kmax * p.period_s << "\n";
  EXPECT_EQ(kmin, 394u);  // t = 1.970
  EXPECT_EQ(kmax, 405u);  // t = 2.025
  EXPECT_NEAR(tr.zmp[kmin], -0.00317, 1e-5);
  EXPECT_NEAR(tr.zmp[kmax], 0.10316, 1e-5);
  // Settles on the new reference.
  EXPECT_NEAR(tr.zmp.back(), 0.1, 1e-6);
  EXPECT_NEAR(tr.c.back(), 0.1, 1e-5);
}

// The notes' warning: a step inside the first preview horizon (t = 1.0 s < 1.6 s) makes the
// ZMP spike to about -0.096 right at the start. With the convention above the spike's minimum
// is the second sample, p(2T) = -0.095686 (p(T) = -0.0854); a step one sample earlier or later
// gives -0.0976 / -0.0938.
TEST(PreviewAxis, StepInsideFirstHorizonSpikes) {
  const PreviewParams p = kajita();
  const PreviewGains g = calcPreviewGains(p);
  const Trace tr = runStep(p, g, 200, 10);
  std::size_t kmin = 0;
  for (std::size_t k = 0; k < tr.zmp.size(); ++k)
    if (tr.zmp[k] < tr.zmp[kmin]) kmin = k;
  EXPECT_EQ(kmin, 2u);
  EXPECT_NEAR(tr.zmp[kmin], -0.096, 5e-4);
}

// A future reference shorter than N_L is padded with its last element, or with p_ref_now
// when empty: same trajectory as spelling the padding out.
TEST(PreviewAxis, ShortFutureIsPadded) {
  const PreviewParams p = kajita();
  const PreviewGains g = calcPreviewGains(p);
  PreviewAxis full(p, g, 0.02), shortf(p, g, 0.02), empty(p, g, 0.02);
  const std::vector<double> padded(320, 0.05);
  const std::vector<double> head(25, 0.05);
  for (int k = 0; k < 300; ++k) {
    full.step(0.05, padded);
    shortf.step(0.05, head);
    empty.step(0.05, {});
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(shortf.state()(i), full.state()(i), 1e-12 * (1 + std::abs(full.state()(i))));
    EXPECT_NEAR(empty.state()(i), full.state()(i), 1e-12 * (1 + std::abs(full.state()(i))));
  }
  // Longer than N_L: the extra entries are ignored.
  PreviewAxis longf(p, g, 0.02);
  std::vector<double> longer(padded);
  longer.resize(400, 7.0);
  for (int k = 0; k < 300; ++k) longf.step(0.05, longer);
  EXPECT_EQ(longf.state(), full.state());
}

}  // namespace

TEST(PreviewTail, ConstantReferenceAwayFromZeroHoldsStill) {
  // With the tail correction a robot standing with its COM on a constant ZMP reference at
  // 0.3 m stays there; the finite-horizon law alone starts it moving (u(0) = -287 c0).
  for (bool tail : {true, false}) {
    PreviewParams p = kajita();
    p.tail_correction = tail;
    const auto g = duet::robot::calcPreviewGains(p);
    duet::robot::PreviewAxis axis(p, g, 0.3);
    double worst = 0;
    for (int k = 0; k < 400; ++k) {
      axis.step(0.3, std::vector<double>(p.preview_steps, 0.3));
      worst = std::max(worst, std::abs(axis.state()[0] - 0.3));
    }
    if (tail)
      EXPECT_LT(worst, 1e-9);
    else
      EXPECT_GT(worst, 1e-4);
  }
}
