#pragma once
// Field-by-field comparison of model specs for the round-trip tests: exact,
// except rotations, which pass through a quaternion (equal to ~1 ulp).

#include <gtest/gtest.h>

#include <string>

#include "floatarm/core/model_spec.hpp"

namespace floatarm::server::testing {

inline void expect_body_eq(const core::BodySpec& a, const core::BodySpec& b,
                           const std::string& at) {
  EXPECT_EQ(a.mass_kg, b.mass_kg) << at;
  EXPECT_EQ(a.com_m, b.com_m) << at;
  EXPECT_EQ(a.inertia_kgm2, b.inertia_kgm2) << at;
}

inline void expect_spec_eq(const core::ModelSpec& a, const core::ModelSpec& b,
                           double rotation_tolerance = 1e-15) {
  EXPECT_EQ(a.base.type, b.base.type);
  expect_body_eq(a.base.body, b.base.body, "base.body");
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    const core::LinkSpec& x = a.links[i];
    const core::LinkSpec& y = b.links[i];
    const std::string at = "links[" + std::to_string(i) + "]";
    EXPECT_EQ(x.name, y.name) << at;
    EXPECT_EQ(x.joint, y.joint) << at;
    EXPECT_EQ(x.axis, y.axis) << at;
    EXPECT_EQ(x.origin.position, y.origin.position) << at;
    EXPECT_LE((x.origin.rotation - y.origin.rotation).cwiseAbs().maxCoeff(), rotation_tolerance)
        << at;
    EXPECT_EQ(x.length_m, y.length_m) << at;
    expect_body_eq(x.body, y.body, at + ".body");
    EXPECT_EQ(x.limits.position_min, y.limits.position_min) << at;
    EXPECT_EQ(x.limits.position_max, y.limits.position_max) << at;
    EXPECT_EQ(x.limits.velocity_max, y.limits.velocity_max) << at;
    EXPECT_EQ(x.limits.torque_max, y.limits.torque_max) << at;
  }
}

}  // namespace floatarm::server::testing
