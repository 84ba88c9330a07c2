#include "floatarm/core/time_scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quintic_test_support.hpp"

namespace floatarm::core {
namespace {

TEST(TimeScaling, RestToRestDurationForPeakSpeed) {
  EXPECT_DOUBLE_EQ(rest_to_rest_duration_for_peak_speed_s(2.0, 0.5), 7.5);  // 15·2/(8·0.5)
  EXPECT_DOUBLE_EQ(rest_to_rest_duration_for_peak_speed_s(-2.0, 0.5), 7.5);
  EXPECT_THROW(rest_to_rest_duration_for_peak_speed_s(1.0, 0.0), std::invalid_argument);
}

TEST(TimeScaling, RestToRestStretchesOnlyWhenNeeded) {
  // Δ = π/2 in 30 s: peak 15π/(16·30) ≈ 0.098 rad/s.
  const double delta = std::numbers::pi / 2;
  auto nominal = scale_rest_to_rest(delta, 30.0, 0.1);
  EXPECT_EQ(nominal.status, TimeScalingStatus::Nominal);
  EXPECT_DOUBLE_EQ(nominal.duration_s, 30.0);
  EXPECT_LE(nominal.peak_speed, 0.1);

  // CANADARM-like 5 deg/s: T = 15 (π/2) / (8 · 5π/180) = 33.75 s.
  const double v = 5.0 * std::numbers::pi / 180.0;
  auto stretched = scale_rest_to_rest(delta, 30.0, v);
  EXPECT_EQ(stretched.status, TimeScalingStatus::Stretched);
  EXPECT_NEAR(stretched.duration_s, 33.75, 1e-12);
  EXPECT_NEAR(stretched.peak_speed, v, 1e-15);
  // The stretched quintic indeed peaks at the limit.
  const auto seg = rest_to_rest_segment(0.0, 0.0, stretched.duration_s, delta);
  EXPECT_NEAR(seg.peak_speed().speed, v, 1e-14);

  auto none = scale_rest_to_rest(delta, 30.0, kNoLimit);
  EXPECT_EQ(none.status, TimeScalingStatus::Nominal);
}

TEST(TimeScaling, CompletionTime) {
  // Required completion in 20 s and the speed allows it: shortened.
  auto shortened = scale_rest_to_rest(1.0, 30.0, 1.0, 20.0);
  EXPECT_EQ(shortened.status, TimeScalingStatus::Shortened);
  EXPECT_DOUBLE_EQ(shortened.duration_s, 20.0);
  // Speed needs 15/(8·0.05) = 37.5 s > 20 s: the speed limit wins and the status says so.
  auto late = scale_rest_to_rest(1.0, 30.0, 0.05, 20.0);
  EXPECT_EQ(late.status, TimeScalingStatus::CompletionTimeExceeded);
  EXPECT_DOUBLE_EQ(late.duration_s, 37.5);
  EXPECT_FALSE(late.message.empty());
  // A minimum peak speed of 0.1 rad/s over Δ = 1 rad means finishing by 18.75 s.
  const double deadline = rest_to_rest_duration_for_peak_speed_s(1.0, 0.1);
  auto min_speed = scale_rest_to_rest(1.0, 30.0, kNoLimit, deadline);
  EXPECT_DOUBLE_EQ(min_speed.duration_s, 18.75);
  EXPECT_NEAR(min_speed.peak_speed, 0.1, 1e-15);
}

TEST(TimeScaling, MultiJointTakesTheSlowestJoint) {
  VecX delta(3);
  delta << 1.0, -2.0, 0.5;
  VecX vmax(3);
  vmax << 0.1, 0.25, kNoLimit;
  // T_j = 15|Δ_j|/(8 V_j): 18.75, 15, 0 -> joint 0 limits at 18.75 s.
  auto r = scale_rest_to_rest(delta, 10.0, vmax);
  EXPECT_EQ(r.status, TimeScalingStatus::Stretched);
  EXPECT_EQ(r.limiting_joint, 0);
  EXPECT_DOUBLE_EQ(r.duration_s, 18.75);
  VecX bad = vmax;
  bad[1] = -1.0;
  try {
    scale_rest_to_rest(delta, 10.0, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed[1]"), std::string::npos);
  }
  EXPECT_THROW(scale_rest_to_rest(delta, 10.0, VecX::Ones(2)), std::invalid_argument);
  EXPECT_THROW(scale_rest_to_rest(delta, -1.0, vmax), std::invalid_argument);
}

TEST(TimeScaling, GeneralSegmentAgreesWithClosedFormForRestToRest) {
  auto general = scale_segment({0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, 5.0, 0.25);
  EXPECT_EQ(general.status, TimeScalingStatus::Stretched);
  EXPECT_NEAR(general.duration_s, 15.0 * 2.0 / (8.0 * 0.25), 1e-9);
  EXPECT_LE(general.peak_speed, 0.25);
}

TEST(TimeScaling, GeneralSegmentIsSmallestFeasible) {
  const QuinticState start{0.0, 0.1, 0.0};
  const QuinticState end{1.5, 0.0, 0.0};
  const double vmax = 0.3;
  auto r = scale_segment(start, end, 2.0, vmax);
  ASSERT_EQ(r.status, TimeScalingStatus::Stretched);
  EXPECT_LE(QuinticSegment(0.0, start, r.duration_s, end).peak_speed().speed, vmax);
  // Slightly shorter violates the limit.
  EXPECT_GT(QuinticSegment(0.0, start, r.duration_s * (1 - 1e-9), end).peak_speed().speed, vmax);
}

TEST(TimeScaling, GeneralSegmentInfeasibleBoundarySpeed) {
  auto r = scale_segment({0.0, 0.5, 0.0}, {1.0, 0.0, 0.0}, 2.0, 0.3);
  EXPECT_EQ(r.status, TimeScalingStatus::SpeedLimitInfeasible);
}

}  // namespace
}  // namespace floatarm::core
