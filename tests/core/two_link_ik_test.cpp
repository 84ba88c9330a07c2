#include "floatarm/core/two_link_ik.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace floatarm::core {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_reaches(const TwoLinkArm& arm, const TwoLinkIkResult& r, const Vec2& target,
                    double tol = 1e-12) {
  ASSERT_EQ(r.status, TwoLinkIkStatus::Solved) << r.message;
  const Vec2 p = two_link_forward(arm, r.theta1_rad, r.theta2_rad);
  EXPECT_NEAR((p - target).norm(), 0.0, tol * (arm.l1_m + arm.l2_m));
}

TEST(TwoLinkIk, ForwardKinematicsOfTheDefaultStart) {
  // θ1 = 45°, θ2 = −90° with 2 m links: the end-effector at (2√2, 0) m (the default start,
  // docs/paper-reading.md §2).
  const Vec2 p = two_link_forward({2.0, 2.0}, kPi / 4, -kPi / 2);
  EXPECT_NEAR(p.x(), 2.0 * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
}

TEST(TwoLinkIk, RoundTripOnRandomTargetsBothBranches) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> elbow(0.05, kPi - 0.05);
  std::uniform_real_distribution<double> nudge(-0.2, 0.2);
  const TwoLinkArm arm{2.0, 1.3};
  for (int trial = 0; trial < 2000; ++trial) {
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;
    const double theta1 = angle(rng);
    const double theta2 = sign * elbow(rng);
    const Vec2 target = two_link_forward(arm, theta1, theta2);
    // Start near the true solution on the same branch: IK must return it.
    const double c1 = theta1 + nudge(rng);
    const double c2 = sign * std::clamp(std::abs(theta2) + nudge(rng), 0.02, kPi - 0.02);
    const auto r = solve_two_link_ik(arm, target, c1, c2);
    expect_reaches(arm, r, target);
    EXPECT_NEAR(r.theta1_rad, theta1, 1e-7);
    EXPECT_NEAR(r.theta2_rad, theta2, 1e-7);
    EXPECT_GT(r.theta2_rad * sign, 0.0);
  }
}

TEST(TwoLinkIk, KeepsTheElbowBranch) {
  const TwoLinkArm arm{2.0, 2.0};
  const Vec2 target(1.0, 2.5);
  const auto up = solve_two_link_ik(arm, target, 0.3, -0.5);
  const auto down = solve_two_link_ik(arm, target, 0.3, 0.5);
  expect_reaches(arm, up, target);
  expect_reaches(arm, down, target);
  EXPECT_LT(up.theta2_rad, 0.0);
  EXPECT_GT(down.theta2_rad, 0.0);
  EXPECT_NEAR(up.theta2_rad, -down.theta2_rad, 1e-12);  // mirror images about r
  // The branch is the sign of sin θ2, not of θ2: 5 rad is −1.28 rad plus 2π.
  const auto wrapped = solve_two_link_ik(arm, target, 0.3, 5.0);
  expect_reaches(arm, wrapped, target);
  EXPECT_LT(std::sin(wrapped.theta2_rad), 0.0);
  EXPECT_LE(std::abs(wrapped.theta2_rad - 5.0), kPi);
}

TEST(TwoLinkIk, NearestRepresentativeAcrossPi) {
  const TwoLinkArm arm{2.0, 1.5};
  // θ1 = 3.2 rad is past +π; atan2 would report it as 3.2 − 2π.
  const Vec2 target = two_link_forward(arm, 3.2, 0.8);
  const auto r = solve_two_link_ik(arm, target, 3.1, 0.7);
  expect_reaches(arm, r, target);
  EXPECT_NEAR(r.theta1_rad, 3.2, 1e-12);
  // Several turns away: the same physical angle, three turns up.
  const auto turns = solve_two_link_ik(arm, target, 3.1 + 6 * kPi, 0.7 - 4 * kPi);
  EXPECT_NEAR(turns.theta1_rad, 3.2 + 6 * kPi, 1e-11);
  EXPECT_NEAR(turns.theta2_rad, 0.8 - 4 * kPi, 1e-11);
  // Coming from below −π.
  const Vec2 low = two_link_forward(arm, -3.3, -0.6);
  const auto r_low = solve_two_link_ik(arm, low, -3.0, -0.5);
  EXPECT_NEAR(r_low.theta1_rad, -3.3, 1e-12);
}

TEST(TwoLinkIk, WorkspaceBoundary) {
  const TwoLinkArm arm{2.0, 1.5};  // annulus 0.5 m <= r <= 3.5 m
  const Vec2 dir = Vec2(3.0, 4.0) / 5.0;
  // On the outer edge: straight arm, θ2 = 0, pointing at the target.
  const auto outer = solve_two_link_ik(arm, 3.5 * dir, 0.5, 0.3);
  expect_reaches(arm, outer, 3.5 * dir);
  EXPECT_NEAR(outer.theta2_rad, 0.0, 1e-7);
  EXPECT_NEAR(outer.theta1_rad, std::atan2(4.0, 3.0), 1e-7);
  // Within the tolerance outside: projected onto the edge, still solved.
  EXPECT_EQ(solve_two_link_ik(arm, 3.5 * (1 + 1e-12) * dir, 0.5, 0.3).status,
            TwoLinkIkStatus::Solved);
  // Clearly outside: the status, and the current angles handed back unchanged.
  const auto out = solve_two_link_ik(arm, (3.5 + 1e-6) * dir, 0.5, 0.3);
  EXPECT_EQ(out.status, TwoLinkIkStatus::OutsideWorkspace);
  EXPECT_EQ(out.theta1_rad, 0.5);
  EXPECT_EQ(out.theta2_rad, 0.3);
  EXPECT_FALSE(out.message.empty());
  // The inner edge: folded arm, |θ2| = π.
  const auto inner = solve_two_link_ik(arm, 0.5 * dir, 0.5, 2.0);
  expect_reaches(arm, inner, 0.5 * dir);
  EXPECT_NEAR(std::abs(inner.theta2_rad), kPi, 1e-6);
  EXPECT_EQ(solve_two_link_ik(arm, (0.5 - 1e-6) * dir, 0.5, 2.0).status,
            TwoLinkIkStatus::OutsideWorkspace);
}

TEST(TwoLinkIk, TargetAtTheShoulderKeepsTheta1) {
  const TwoLinkArm arm{2.0, 2.0};
  const auto r = solve_two_link_ik(arm, Vec2::Zero(), 0.7, -1.0);
  expect_reaches(arm, r, Vec2::Zero());
  EXPECT_EQ(r.theta1_rad, 0.7);
  EXPECT_NEAR(r.theta2_rad, -kPi, 1e-12);  // folded, nearest to −1.0
  // Unequal links never reach their shoulder.
  EXPECT_EQ(solve_two_link_ik({2.0, 1.0}, Vec2::Zero(), 0.7, -1.0).status,
            TwoLinkIkStatus::OutsideWorkspace);
}

TEST(TwoLinkIk, StraightArmTakesTheNearerBranch) {
  const TwoLinkArm arm{2.0, 2.0};
  // From (0, 0) to (2, 2): C = 0; branch + gives (0, π/2), branch − gives (π/2, −π/2).
  const auto r = solve_two_link_ik(arm, Vec2(2.0, 2.0), 0.0, 0.0);
  expect_reaches(arm, r, Vec2(2.0, 2.0));
  EXPECT_NEAR(r.theta1_rad, 0.0, 1e-12);
  EXPECT_NEAR(r.theta2_rad, kPi / 2, 1e-12);
  // Symmetric target on the x axis: a tie, resolved to θ2 < 0.
  const auto tie = solve_two_link_ik(arm, Vec2(3.0, 0.0), 0.0, 0.0);
  expect_reaches(arm, tie, Vec2(3.0, 0.0));
  EXPECT_LT(tie.theta2_rad, 0.0);
  EXPECT_GT(tie.theta1_rad, 0.0);
  // Folded at exactly π (sin π is 1.2e-16, not 0) counts as folded, not as a branch.
  const auto folded = solve_two_link_ik(arm, Vec2(0.0, 1.0), kPi / 2, kPi);
  expect_reaches(arm, folded, Vec2(0.0, 1.0));
  EXPECT_LT(std::sin(folded.theta2_rad), 0.0);  // the tie goes to the negative branch
}

TEST(TwoLinkIk, JointLimits) {
  const TwoLinkArm arm{2.0, 2.0};
  TwoLinkIkOptions limited;
  limited.joint_limits = {AngleRange{-kPi, kPi}, AngleRange{-kPi, kPi}};
  // From the default start (45°, −90°), the elbow-up solution for (−2, 1) m needs
  // θ1 = atan2(1, −2) − atan2(−2 sin α, 2 − 0.75), α = acos(−0.375): about 3.655 rad > π.
  const Vec2 target(-2.0, 1.0);
  const auto free = solve_two_link_ik(arm, target, kPi / 4, -kPi / 2);
  expect_reaches(arm, free, target);
  const double alpha = std::acos(-0.375);
  EXPECT_NEAR(free.theta1_rad, std::atan2(1.0, -2.0) - std::atan2(-2.0 * std::sin(alpha), 1.25),
              1e-12);
  EXPECT_GT(free.theta1_rad, kPi);
  const auto hit = solve_two_link_ik(arm, target, kPi / 4, -kPi / 2, limited);
  EXPECT_EQ(hit.status, TwoLinkIkStatus::JointLimit);
  EXPECT_EQ(hit.theta1_rad, free.theta1_rad);  // the required angles are reported
  EXPECT_NE(hit.message.find("joint 1"), std::string::npos) << hit.message;
  // Joint 2's limit.
  TwoLinkIkOptions elbow_limited;
  elbow_limited.joint_limits[1] = AngleRange{-1.0, 1.0};
  const auto bent = solve_two_link_ik(arm, Vec2(1.0, 1.0), 0.0, 0.5, elbow_limited);
  EXPECT_EQ(bent.status, TwoLinkIkStatus::JointLimit);
  EXPECT_NE(bent.message.find("joint 2"), std::string::npos) << bent.message;
  // Limits are inclusive.
  TwoLinkIkOptions exact;
  const auto base = solve_two_link_ik(arm, Vec2(1.0, 2.0), 0.3, 0.5);
  exact.joint_limits[0] = AngleRange{base.theta1_rad, base.theta1_rad};
  EXPECT_EQ(solve_two_link_ik(arm, Vec2(1.0, 2.0), 0.3, 0.5, exact).status,
            TwoLinkIkStatus::Solved);
}

TEST(TwoLinkIk, InvalidParametersThrowNamingTheField) {
  auto expect_field = [](auto f, const std::string& field) {
    try {
      f();
      ADD_FAILURE() << "expected an exception naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_field([] { solve_two_link_ik({0.0, 1.0}, Vec2(1, 0), 0, 0); }, "arm.l1_m");
  expect_field([] { solve_two_link_ik({1.0, std::nan("")}, Vec2(1, 0), 0, 0); }, "arm.l2_m");
  expect_field([] { solve_two_link_ik({1.0, 1.0}, Vec2(std::nan(""), 0), 0, 0); }, "target_m");
  expect_field(
      [] {
        solve_two_link_ik({1.0, 1.0}, Vec2(1, 0), std::numeric_limits<double>::infinity(), 0);
      },
      "theta1_current_rad");
  TwoLinkIkOptions bad;
  bad.joint_limits[1] = AngleRange{1.0, -1.0};
  expect_field(
      [&] {
        solve_two_link_ik({1.0, 1.0}, Vec2(1, 0), 0, 0, bad);
      },
      "options.joint_limits[1].min_rad");
}

}  // namespace
}  // namespace floatarm::core
