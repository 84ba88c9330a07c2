#include "floatarm/core/quintic_segment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "floatarm/core/time_scaling.hpp"  // kNoLimit
#include "quintic_test_support.hpp"

namespace floatarm::core {
namespace {

constexpr double kTol = 1e-12;

// Dense-sampling maximum of |q̇| on [t0, tf], a lower bound on the true peak.
double sampled_peak(const QuinticSegment& seg, int n = 20000) {
  double best = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = seg.t0_s() + seg.duration_s() * i / n;
    best = std::max(best, std::abs(velocity(seg, t)));
  }
  return best;
}

TEST(QuinticSegment, MeetsAllSixBoundaryConditions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double t0 = 10.0 * std::abs(u(rng));
    const double tf = t0 + 0.1 + 10.0 * std::abs(u(rng));
    const QuinticState start{u(rng), u(rng), u(rng)};
    const QuinticState end{u(rng), u(rng), u(rng)};
    const QuinticSegment seg(t0, start, tf, end);
    expect_state_near(seg.evaluate(t0), start, kTol);
    expect_state_near(seg.evaluate(tf), end, kTol);
  }
}

TEST(QuinticSegment, DerivativesAreConsistentWithPosition) {
  const QuinticSegment seg(1.0, {0.3, -0.2, 0.5}, 4.0, {1.7, 0.4, -0.1});
  const double h = 1e-5;
  for (double t = 1.1; t < 3.9; t += 0.37) {
    const double qd_fd = (position(seg, t + h) - position(seg, t - h)) / (2 * h);
    const double qdd_fd = (velocity(seg, t + h) - velocity(seg, t - h)) / (2 * h);
    EXPECT_NEAR(velocity(seg, t), qd_fd, 1e-8);
    EXPECT_NEAR(acceleration(seg, t), qdd_fd, 1e-8);
  }
}

TEST(QuinticSegment, CoefficientsMatchEq22) {
  const QuinticSegment seg(2.0, {0.3, -0.2, 0.5}, 5.0, {1.7, 0.4, -0.1});
  const auto a = seg.coefficients();
  // a0 = c0, a1 = ċ0, a2 = c̈0 / 2 (eqs 22–27 at τ = 0).
  EXPECT_NEAR(a[0], 0.3, kTol);
  EXPECT_NEAR(a[1], -0.2, kTol);
  EXPECT_NEAR(a[2], 0.25, kTol);
  for (double t = 2.0; t <= 5.0; t += 0.25) {
    const double tau = t - 2.0;
    double c = 0.0;
    for (int i = 5; i >= 0; --i) c = c * tau + a[static_cast<std::size_t>(i)];
    EXPECT_NEAR(position(seg, t), c, 1e-12);
  }
}

TEST(QuinticSegment, RestToRestClosedForm) {
  // q(s) = q0 + Δ(10 s³ − 15 s⁴ + 6 s⁵): at mid-move q = q0 + Δ/2, q̇ = 15Δ/(8T), q̈ = 0.
  const double q0 = 0.5;
  const double delta = -1.2;
  const double T = 3.0;
  const auto seg = rest_to_rest_segment(1.0, q0, 1.0 + T, q0 + delta);
  const auto mid = seg.evaluate(1.0 + T / 2);
  EXPECT_NEAR(mid.q, q0 + delta / 2, kTol);
  EXPECT_NEAR(mid.qd, 15.0 * delta / (8.0 * T), kTol);
  EXPECT_NEAR(mid.qdd, 0.0, kTol);
  // s = 1/4: 10/64 − 15/256 + 6/1024 = 106/1024.
  EXPECT_NEAR(position(seg, 1.0 + T / 4), q0 + delta * 106.0 / 1024.0, kTol);
}

TEST(QuinticSegment, HoldsOutsideItsInterval) {
  const QuinticSegment seg(1.0, {0.2, 0.3, 0.4}, 2.0, {1.0, -0.5, 0.7});
  expect_state_near(seg.evaluate(0.5), QuinticState{0.2, 0.0, 0.0}, 0.0);
  expect_state_near(seg.evaluate(2.5), QuinticState{1.0, 0.0, 0.0}, 0.0);
  // At the ends themselves, the polynomial's boundary values.
  EXPECT_NEAR(velocity(seg, 1.0), 0.3, kTol);
  EXPECT_NEAR(velocity(seg, 2.0), -0.5, kTol);
}

TEST(QuinticSegment, RejectsInvalidParameters) {
  EXPECT_THROW(QuinticSegment(1.0, {}, 1.0, {}), std::invalid_argument);
  EXPECT_THROW(QuinticSegment(1.0, {}, 0.5, {}), std::invalid_argument);
  EXPECT_THROW(QuinticSegment(0.0, {std::nan(""), 0, 0}, 1.0, {}), std::invalid_argument);
  EXPECT_THROW(QuinticSegment(0.0, {}, kNoLimit, {}), std::invalid_argument);
  try {
    QuinticSegment(0.0, {}, 1.0, {0.0, 0.0, std::nan("")});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("end.qdd"), std::string::npos) << e.what();
  }
}

TEST(QuinticSegment, PeakSpeedRestToRestIsFifteenEighths) {
  for (double delta : {2.0, -0.7, 1e-6, 123.0}) {
    const double T = 7.5;
    const auto seg = rest_to_rest_segment(3.0, 1.0, 3.0 + T, 1.0 + delta);
    const PeakSpeed peak = seg.peak_speed();
    EXPECT_NEAR(peak.speed, 15.0 * std::abs(delta) / (8.0 * T), 1e-13 * std::abs(delta) + 1e-15);
    EXPECT_NEAR(peak.t_s, 3.0 + T / 2, 1e-6);
  }
}

TEST(QuinticSegment, PeakSpeedZeroForStillSegment) {
  const auto seg = rest_to_rest_segment(0.0, 1.0, 2.0, 1.0);
  EXPECT_EQ(seg.peak_speed().speed, 0.0);
}

TEST(QuinticSegment, PeakSpeedMatchesDenseSamplingOnRandomSegments) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double T = 0.2 + 5.0 * std::abs(u(rng));
    const QuinticSegment seg(0.0, {u(rng), u(rng), 3 * u(rng)}, T, {u(rng), u(rng), 3 * u(rng)});
    const PeakSpeed peak = seg.peak_speed();
    const double sampled = sampled_peak(seg);
    // The exact peak is an upper bound of every sample and is attained where reported.
    EXPECT_GE(peak.speed, sampled - 1e-12);
    EXPECT_NEAR(peak.speed, sampled, 1e-6 * (1.0 + sampled));
    EXPECT_NEAR(std::abs(velocity(seg, peak.t_s)), peak.speed, 1e-12 * (1.0 + peak.speed));
    EXPECT_GE(peak.t_s, 0.0);
    EXPECT_LE(peak.t_s, T);
    // Interior peak: the acceleration vanishes there.
    if (peak.t_s > 1e-9 && peak.t_s < T - 1e-9) {
      EXPECT_NEAR(acceleration(seg, peak.t_s), 0.0, 1e-9 * (1.0 + peak.speed / T));
    }
  }
}

TEST(QuinticSegment, PeakSpeedAtBoundaryWhenLargest) {
  // Decelerating from 3 to 0 over a tiny distance: the start speed is the peak.
  const QuinticSegment seg(0.0, {0.0, 3.0, 0.0}, 1.0, {1.2, 0.0, 0.0});
  const PeakSpeed peak = seg.peak_speed();
  EXPECT_GE(peak.speed, 3.0);
  EXPECT_NEAR(peak.speed, sampled_peak(seg), 1e-6);
}

}  // namespace
}  // namespace floatarm::core
