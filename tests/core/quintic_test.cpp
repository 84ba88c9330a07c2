#include "floatarm/core/quintic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace floatarm::core {
namespace {

constexpr double kTol = 1e-12;

void expect_state_near(const QuinticState& actual, const QuinticState& expected, double tol) {
  EXPECT_NEAR(actual.q, expected.q, tol);
  EXPECT_NEAR(actual.qd, expected.qd, tol);
  EXPECT_NEAR(actual.qdd, expected.qdd, tol);
}

// Dense-sampling maximum of |q̇| on [t0, tf], a lower bound on the true peak.
double sampled_peak(const QuinticSegment& seg, int n = 20000) {
  double best = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = seg.t0_s() + seg.duration_s() * i / n;
    best = std::max(best, std::abs(seg.velocity(t)));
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
    const double qd_fd = (seg.position(t + h) - seg.position(t - h)) / (2 * h);
    const double qdd_fd = (seg.velocity(t + h) - seg.velocity(t - h)) / (2 * h);
    EXPECT_NEAR(seg.velocity(t), qd_fd, 1e-8);
    EXPECT_NEAR(seg.acceleration(t), qdd_fd, 1e-8);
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
    EXPECT_NEAR(seg.position(t), c, 1e-12);
  }
}

TEST(QuinticSegment, RestToRestClosedForm) {
  // q(s) = q0 + Δ(10 s³ − 15 s⁴ + 6 s⁵): at mid-move q = q0 + Δ/2, q̇ = 15Δ/(8T), q̈ = 0.
  const double q0 = 0.5;
  const double delta = -1.2;
  const double T = 3.0;
  const auto seg = QuinticSegment::rest_to_rest(1.0, q0, 1.0 + T, q0 + delta);
  const auto mid = seg.evaluate(1.0 + T / 2);
  EXPECT_NEAR(mid.q, q0 + delta / 2, kTol);
  EXPECT_NEAR(mid.qd, 15.0 * delta / (8.0 * T), kTol);
  EXPECT_NEAR(mid.qdd, 0.0, kTol);
  // s = 1/4: 10/64 − 15/256 + 6/1024 = 106/1024.
  EXPECT_NEAR(seg.position(1.0 + T / 4), q0 + delta * 106.0 / 1024.0, kTol);
}

TEST(QuinticSegment, HoldsOutsideItsInterval) {
  const QuinticSegment seg(1.0, {0.2, 0.3, 0.4}, 2.0, {1.0, -0.5, 0.7});
  expect_state_near(seg.evaluate(0.5), QuinticState{0.2, 0.0, 0.0}, 0.0);
  expect_state_near(seg.evaluate(2.5), QuinticState{1.0, 0.0, 0.0}, 0.0);
  // At the ends themselves, the polynomial's boundary values.
  EXPECT_NEAR(seg.velocity(1.0), 0.3, kTol);
  EXPECT_NEAR(seg.velocity(2.0), -0.5, kTol);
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
    const auto seg = QuinticSegment::rest_to_rest(3.0, 1.0, 3.0 + T, 1.0 + delta);
    const PeakSpeed peak = seg.peak_speed();
    EXPECT_NEAR(peak.speed, 15.0 * std::abs(delta) / (8.0 * T), 1e-13 * std::abs(delta) + 1e-15);
    EXPECT_NEAR(peak.t_s, 3.0 + T / 2, 1e-6);
  }
}

TEST(QuinticSegment, PeakSpeedZeroForStillSegment) {
  const auto seg = QuinticSegment::rest_to_rest(0.0, 1.0, 2.0, 1.0);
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
    EXPECT_NEAR(std::abs(seg.velocity(peak.t_s)), peak.speed, 1e-12 * (1.0 + peak.speed));
    EXPECT_GE(peak.t_s, 0.0);
    EXPECT_LE(peak.t_s, T);
    // Interior peak: the acceleration vanishes there.
    if (peak.t_s > 1e-9 && peak.t_s < T - 1e-9) {
      EXPECT_NEAR(seg.acceleration(peak.t_s), 0.0, 1e-9 * (1.0 + peak.speed / T));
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

// ---------------------------------------------------------------------------------------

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
  const auto seg = QuinticSegment::rest_to_rest(0.0, 0.0, stretched.duration_s, delta);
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

// ---------------------------------------------------------------------------------------

TEST(JointTrajectory, RestToRestEvaluate) {
  VecX q0(2), qf(2);
  q0 << std::numbers::pi / 4, -std::numbers::pi / 2;
  qf << 1.0, 0.5;
  auto traj = JointTrajectory::rest_to_rest(0.0, 30.0, q0, qf);
  ASSERT_EQ(traj.num_joints(), 2u);
  VecX q(2), qd(2), qdd(2);
  traj.evaluate(0.0, q, qd, qdd);
  EXPECT_NEAR((q - q0).norm(), 0.0, kTol);
  EXPECT_NEAR(qd.norm() + qdd.norm(), 0.0, kTol);
  traj.evaluate(30.0, q, qd, qdd);
  EXPECT_NEAR((q - qf).norm(), 0.0, kTol);
  EXPECT_NEAR(qd.norm() + qdd.norm(), 0.0, kTol);
  traj.evaluate(15.0, q, qd, qdd);
  EXPECT_NEAR((q - 0.5 * (q0 + qf)).norm(), 0.0, kTol);
}

TEST(JointTrajectory, ReplanMatchesBoundaryConditionsAtBothEnds) {
  VecX q0(2), qf(2);
  q0 << 0.785, -1.571;
  qf << 1.2, 0.3;
  auto traj = JointTrajectory::rest_to_rest(0.0, 30.0, q0, qf);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  double t = 0.0;
  for (int k = 0; k < 14; ++k) {
    t += 1.0 + 1.5 * std::abs(u(rng));  // updates well before 30 s
    VecX q(2), qd(2), qdd(2);
    traj.evaluate(t, q, qd, qdd);
    // Measured state = desired plus a tracking error; the previous desired q̈ is kept.
    const VecX q_meas = q + VecX::Constant(2, u(rng));
    const VecX qd_meas = qd + VecX::Constant(2, 0.1 * u(rng));
    const VecX qf_new = qf + VecX::Constant(2, u(rng));
    ASSERT_EQ(traj.replan_at(t, q_meas, qd_meas, qdd, qf_new), ReplanStatus::Replanned);
    EXPECT_DOUBLE_EQ(traj.t0_s(), t);
    EXPECT_DOUBLE_EQ(traj.tf_s(), 30.0);  // the final time is kept
    VecX q1(2), qd1(2), qdd1(2);
    traj.evaluate(t, q1, qd1, qdd1);
    EXPECT_NEAR((q1 - q_meas).cwiseAbs().maxCoeff(), 0.0, kTol);
    EXPECT_NEAR((qd1 - qd_meas).cwiseAbs().maxCoeff(), 0.0, kTol);
    EXPECT_NEAR((qdd1 - qdd).cwiseAbs().maxCoeff(), 0.0, kTol);
    traj.evaluate(30.0, q1, qd1, qdd1);
    EXPECT_NEAR((q1 - qf_new).cwiseAbs().maxCoeff(), 0.0, kTol);
    EXPECT_NEAR(qd1.cwiseAbs().maxCoeff(), 0.0, kTol);
    EXPECT_NEAR(qdd1.cwiseAbs().maxCoeff(), 0.0, kTol);
  }
  EXPECT_EQ(traj.num_replans(), 14);
}

TEST(JointTrajectory, ReplanFromDesiredIsContinuousInPositionVelocityAcceleration) {
  VecX q0(1), qf(1), qf_new(1);
  q0 << 0.0;
  qf << 1.0;
  qf_new << 1.4;
  auto traj = JointTrajectory::rest_to_rest(0.0, 10.0, q0, qf);
  const QuinticState before = traj.segment(0).evaluate(8.0);
  ASSERT_EQ(traj.replan_from_desired_at(8.0, qf_new), ReplanStatus::Replanned);
  expect_state_near(traj.segment(0).evaluate(8.0), before, kTol);
  expect_state_near(traj.segment(0).evaluate(10.0), QuinticState{1.4, 0.0, 0.0}, kTol);
}

TEST(JointTrajectory, ReplanAtOrAfterFinalTimeIsTooLate) {
  VecX q0 = VecX::Zero(2), qf = VecX::Ones(2), z = VecX::Zero(2);
  auto traj = JointTrajectory::rest_to_rest(0.0, 5.0, q0, qf);
  EXPECT_EQ(traj.replan_at(5.0, qf, z, z, 2 * qf), ReplanStatus::TooLate);
  EXPECT_EQ(traj.replan_at(6.0, qf, z, z, 2 * qf), ReplanStatus::TooLate);
  EXPECT_EQ(traj.num_replans(), 0);
  EXPECT_DOUBLE_EQ(traj.segment(1).end().q, 1.0);
}

TEST(JointTrajectory, RejectsInvalidReplans) {
  VecX q0 = VecX::Zero(2), qf = VecX::Ones(2), z = VecX::Zero(2);
  auto traj = JointTrajectory::rest_to_rest(1.0, 5.0, q0, qf);
  EXPECT_THROW(traj.replan_at(0.5, q0, z, z, qf), std::invalid_argument);  // before start
  EXPECT_THROW(traj.replan_at(2.0, VecX::Zero(3), z, z, qf), std::invalid_argument);
  VecX nan_q = q0;
  nan_q[1] = std::nan("");
  EXPECT_THROW(traj.replan_at(2.0, nan_q, z, z, qf), std::invalid_argument);
  EXPECT_THROW(traj.replan_at(std::nan(""), q0, z, z, qf), std::invalid_argument);
  // A failed replan leaves every joint untouched.
  EXPECT_DOUBLE_EQ(traj.t0_s(), 1.0);
  EXPECT_DOUBLE_EQ(traj.segment(0).end().q, 1.0);
  EXPECT_THROW(JointTrajectory(std::vector<QuinticSegment>{}), std::invalid_argument);
  EXPECT_THROW(JointTrajectory({QuinticSegment::rest_to_rest(0, 0, 1, 1),
                                QuinticSegment::rest_to_rest(0, 0, 2, 1)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace floatarm::core
