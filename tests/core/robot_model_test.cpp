// The model is built from a validated spec: bad specs are refused with the
// field named; derived quantities (masses, lengths, nominal inertias) are right.

#include "floatarm/core/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/paper_system.hpp"

namespace floatarm::core {
namespace {

std::string rejected_field(const std::function<void(ModelSpec&)>& corrupt,
                           BaseType type = BaseType::Planar) {
  ModelSpec spec = paper_model_spec(3.0);
  if (type == BaseType::Spatial) {
    spec.base.type = BaseType::Spatial;
    spec.base.body.inertia_kgm2 = Vec3(400, 400, 800).asDiagonal();
    for (auto& link : spec.links) link.body.inertia_kgm2 = Vec3(1, 33.4, 33.4).asDiagonal();
  }
  corrupt(spec);
  try {
    RobotModel model(spec);
  } catch (const SpecError& e) {
    EXPECT_FALSE(e.message().empty());
    return e.field();
  }
  return "<accepted>";
}

TEST(RobotModel, BadSpecsAreRejectedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.base.body.mass_kg = -1; }), "base.body.mass_kg");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.base.body.mass_kg = 0; }), "base.body.mass_kg");
  EXPECT_EQ(rejected_field([&](ModelSpec& s) { s.links[1].body.mass_kg = nan; }), "links[1].body.mass_kg");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links.clear(); }), "links");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].axis = Vec3::Zero(); }), "links[0].axis");
  EXPECT_EQ(rejected_field([&](ModelSpec& s) { s.links[0].axis.x() = nan; }), "links[0].axis");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[1].body.inertia_kgm2(2, 2) = -5; }),
            "links[1].body.inertia_kgm2");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[1].body.inertia_kgm2(0, 1) = 3; }),
            "links[1].body.inertia_kgm2");  // not symmetric
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].length_m = -2; }), "links[0].length_m");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].limits.torque_max = 0; }),
            "links[0].limits.torque_max");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].limits.position_min = 1, s.links[0].limits.position_max = -1; }),
            "links[0].limits.position_min");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].origin.rotation(0, 0) = 2; }),
            "links[0].origin.rotation");
  // Planar bases keep every joint in the plane.
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].axis = Vec3::UnitX(); }), "links[0].axis");
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[1].origin.position.z() = 0.3; }),
            "links[1].origin.position");
  // A spatial body must be physical (triangle inequality of principal moments).
  EXPECT_EQ(rejected_field([](ModelSpec& s) { s.links[0].body.inertia_kgm2 = Vec3(1, 1, 5).asDiagonal(); },
                           BaseType::Spatial),
            "links[0].body.inertia_kgm2");
  EXPECT_EQ(rejected_field([](ModelSpec&) {}, BaseType::Spatial), "<accepted>");
  ModelSpec too_long = paper_model_spec();
  too_long.links.resize(kMaxLinks + 1, too_long.links[1]);
  EXPECT_THROW(RobotModel{too_long}, SpecError);
}

TEST(RobotModel, PaperSystemHasThePapersMassPropertiesAndGeometry) {
  const RobotModel model(paper_model_spec(3.0));
  EXPECT_EQ(model.nq(), 5);
  EXPECT_EQ(model.nv(), 5);
  EXPECT_DOUBLE_EQ(model.base_body().mass_kg, 600.0);  // §8.1: M_B = 600 kg at R_M = 3
  EXPECT_DOUBLE_EQ(model.mass_ratio(), 3.0);
  EXPECT_DOUBLE_EQ(model.arm_length_m(), 4.0);
  EXPECT_DOUBLE_EQ(model.link(0).body.inertia_kgm2(2, 2), 100.0 * 4.0 / 12.0);  // m l²/12
  EXPECT_DOUBLE_EQ(model.base_body().inertia_kgm2(2, 2), 600.0 * 8.0 / 12.0);   // M_B (a²+a²)/12
  const VecX q0 = paper_initial_configuration(model);
  // Shoulder at the inertial origin, end-effector at (2√2, 0) m (docs/paper-reading.md §2).
  const Vec3 ee = end_effector_position(model, q0);
  EXPECT_NEAR(ee.x(), 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(ee.y(), 0.0, 1e-12);
  const auto poses = link_world_poses(model, q0);
  EXPECT_LT(poses[1].position.norm(), 1e-12);
}

TEST(RobotModel, NominalJointInertiaOfTheStraightPaperArm) {
  const RobotModel model(paper_model_spec(3.0));
  // Straight arm about the shoulder: m l²/3 + (m l²/12 + m (1.5 l)²); about the elbow: m l²/3.
  const double m = 100, l = 2;
  EXPECT_NEAR(model.nominal_joint_inertia()[0], m * l * l / 3 + m * l * l / 12 + m * 2.25 * l * l, 1e-9);
  EXPECT_NEAR(model.nominal_joint_inertia()[1], m * l * l / 3, 1e-9);
}

TEST(RobotModel, AxesAreNormalised) {
  ModelSpec spec = paper_model_spec();
  spec.links[0].axis = Vec3(0, 0, 3);
  const RobotModel model(spec);
  EXPECT_DOUBLE_EQ(model.link(0).axis.norm(), 1.0);
}

}  // namespace
}  // namespace floatarm::core
