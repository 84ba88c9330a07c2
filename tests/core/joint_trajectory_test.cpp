#include "floatarm/core/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "quintic_test_support.hpp"

namespace floatarm::core {
namespace {

constexpr double kTol = 1e-12;

TEST(JointTrajectory, RestToRestEvaluate) {
  VecX q0(2), qf(2);
  q0 << std::numbers::pi / 4, -std::numbers::pi / 2;
  qf << 1.0, 0.5;
  auto traj = rest_to_rest_trajectory(0.0, 30.0, q0, qf);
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
  auto traj = rest_to_rest_trajectory(0.0, 30.0, q0, qf);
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
  auto traj = rest_to_rest_trajectory(0.0, 10.0, q0, qf);
  const QuinticState before = traj.segment(0).evaluate(8.0);
  ASSERT_EQ(traj.replan_from_desired_at(8.0, qf_new), ReplanStatus::Replanned);
  expect_state_near(traj.segment(0).evaluate(8.0), before, kTol);
  expect_state_near(traj.segment(0).evaluate(10.0), QuinticState{1.4, 0.0, 0.0}, kTol);
}

TEST(JointTrajectory, ReplanAtOrAfterFinalTimeIsTooLate) {
  VecX q0 = VecX::Zero(2), qf = VecX::Ones(2), z = VecX::Zero(2);
  auto traj = rest_to_rest_trajectory(0.0, 5.0, q0, qf);
  EXPECT_EQ(traj.replan_at(5.0, qf, z, z, 2 * qf), ReplanStatus::TooLate);
  EXPECT_EQ(traj.replan_at(6.0, qf, z, z, 2 * qf), ReplanStatus::TooLate);
  EXPECT_EQ(traj.num_replans(), 0);
  EXPECT_DOUBLE_EQ(traj.segment(1).end().q, 1.0);
}

TEST(JointTrajectory, RejectsInvalidReplans) {
  VecX q0 = VecX::Zero(2), qf = VecX::Ones(2), z = VecX::Zero(2);
  auto traj = rest_to_rest_trajectory(1.0, 5.0, q0, qf);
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
  EXPECT_THROW(
      JointTrajectory({rest_to_rest_segment(0, 0, 1, 1), rest_to_rest_segment(0, 0, 2, 1)}),
      std::invalid_argument);
}

}  // namespace
}  // namespace floatarm::core
