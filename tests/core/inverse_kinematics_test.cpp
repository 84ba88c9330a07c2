// Fixed-base IK as the updating algorithm uses it: with the base held at a
// measured pose, the solution must put the end-effector on the target.

#include "floatarm/core/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/paper_system.hpp"
#include "random_models.hpp"

namespace floatarm::core {
namespace {

// The end-effector for `joints` with the base at `base` (full forward kinematics).
Vec3 tip_for(const RobotModel& model, const Pose& base, const VecX& joints) {
  Pose frame = base;
  for (int i = 0; i < model.num_links(); ++i) frame = frame.compose(joint_child_pose(model.link(i), joints(i)));
  return frame.transform_point(Vec3(model.link(model.num_links() - 1).length_m, 0, 0));
}

Pose random_planar_base(std::mt19937_64& rng) {
  return Pose{Vec3(testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1), 0),
              rotation_z(testing::uniform(rng, -3, 3))};
}

TEST(InverseKinematics, PaperArmUsesTheClosedFormAndReachesTheTarget) {
  const RobotModel model(paper_model_spec(3.0));
  ASSERT_TRUE(closed_form_two_link_applies(model));
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose base = random_planar_base(rng);
    const VecX truth = testing::random_vector(rng, 2, 3.0);
    const Vec3 target = tip_for(model, base, truth);
    const VecX start = truth + testing::random_vector(rng, 2, 0.3);
    const IkResult closed = solve_inverse_kinematics(model, base, target, start);
    ASSERT_TRUE(closed.solved()) << closed.message;
    EXPECT_LT((tip_for(model, base, closed.joint_positions) - target).norm(), 1e-9);
    IkOptions dls;
    dls.method = IkMethod::DampedLeastSquares;
    const IkResult numeric = solve_inverse_kinematics(model, base, target, start, dls);
    ASSERT_TRUE(numeric.solved()) << numeric.message;
    EXPECT_LT((tip_for(model, base, numeric.joint_positions) - target).norm(), 1e-8);
  }
}

TEST(InverseKinematics, DampedLeastSquaresReachesTargetsOfSpatialArms) {
  std::mt19937_64 rng(22);
  for (int links : {3, 6}) {
    const RobotModel model(testing::random_spatial_spec(rng, links, 5.0));
    ASSERT_FALSE(closed_form_two_link_applies(model));
    int solved = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const Pose base{Vec3::Random(), testing::random_rotation(rng)};
      const VecX truth = testing::random_vector(rng, links, 1.5);
      const Vec3 target = tip_for(model, base, truth);
      const VecX start = truth + testing::random_vector(rng, links, 0.1);
      const IkResult result = solve_inverse_kinematics(model, base, target, start);
      if (result.solved()) {
        ++solved;
        EXPECT_LT((tip_for(model, base, result.joint_positions) - target).norm(), 1e-8);
      }
    }
    EXPECT_GE(solved, 95) << links << " links";  // from a nearby start, DLS must converge
  }
}

TEST(InverseKinematics, TargetsBeyondReachAreOutsideTheWorkspace) {
  const RobotModel model(paper_model_spec(3.0));
  const Pose base{Vec3(0, -1, 0), Mat3::Identity()};  // shoulder at the origin
  const VecX start = Eigen::Vector2d(0.7, -1.5);
  for (IkMethod method : {IkMethod::ClosedFormTwoLink, IkMethod::DampedLeastSquares}) {
    IkOptions options;
    options.method = method;
    const IkResult result = solve_inverse_kinematics(model, base, Vec3(4.2, 0.3, 0), start, options);
    EXPECT_EQ(result.status, IkStatus::OutsideWorkspace);
    EXPECT_EQ(result.joint_positions, start);
  }
}

TEST(InverseKinematics, JointLimitsAreReportedWhenEnforced) {
  ModelSpec spec = paper_model_spec(3.0);
  for (auto& link : spec.links) {
    link.limits.position_min = -std::numbers::pi;
    link.limits.position_max = std::numbers::pi;
  }
  const RobotModel model(spec);
  const Pose base{Vec3(0, -1, 0), Mat3::Identity()};
  // Elbow-up branch kept from θ1 near 170°: a target behind-left needs θ1 past 180°.
  const VecX start = Eigen::Vector2d(3.0, -1.0);
  const Vec3 target(-2.0, -1.5, 0);
  IkOptions options;
  EXPECT_TRUE(solve_inverse_kinematics(model, base, target, start, options).solved());
  options.enforce_joint_limits = true;
  const IkResult limited = solve_inverse_kinematics(model, base, target, start, options);
  EXPECT_EQ(limited.status, IkStatus::JointLimit);
}

}  // namespace
}  // namespace floatarm::core
