#pragma once
// Random but physical models and states for the property tests: bodies from
// boxes (so inertias obey the triangle inequality), random joint axes, mixed
// revolute and prismatic joints, random mount poses.

#include <random>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/robot_model.hpp"

namespace floatarm::testing {

using core::Mat3;
using core::Vec3;
using core::VecX;

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Mat3 random_rotation(std::mt19937_64& rng) {
  core::Quat q(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  q.normalize();
  return q.toRotationMatrix();
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  Vec3 a(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  return a.norm() < 1e-3 ? Vec3::UnitZ() : a.normalized();
}

// A solid box of random size and orientation about its centre.
inline core::BodySpec random_body(std::mt19937_64& rng, double mass_kg, const Vec3& com) {
  const double a = uniform(rng, 0.1, 2.0), b = uniform(rng, 0.1, 2.0), c = uniform(rng, 0.1, 2.0);
  const Vec3 moments(mass_kg * (b * b + c * c) / 12, mass_kg * (a * a + c * c) / 12,
                     mass_kg * (a * a + b * b) / 12);
  const Mat3 R = random_rotation(rng);
  core::BodySpec body;
  body.mass_kg = mass_kg;
  body.com_m = com;
  body.inertia_kgm2 = R * moments.asDiagonal() * R.transpose();
  return body;
}

// A spatial base with `links` links; joint types alternate unless all_revolute.
inline core::ModelSpec random_spatial_spec(std::mt19937_64& rng, int links, double mass_ratio) {
  core::ModelSpec spec;
  spec.base.type = core::BaseType::Spatial;
  for (int i = 0; i < links; ++i) {
    core::LinkSpec link;
    link.name = "link" + std::to_string(i);
    link.joint = (i % 3 == 1) ? core::JointType::Prismatic : core::JointType::Revolute;
    link.axis = random_unit(rng) * uniform(rng, 0.5, 2.0);  // not unit: the model normalises
    link.length_m = uniform(rng, 0.3, 2.0);
    const double previous_length = i == 0 ? 0.0 : spec.links.back().length_m;
    link.origin.position = i == 0 ? Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1))
                                  : Vec3(previous_length, uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2));
    link.origin.rotation = random_rotation(rng);
    link.body = random_body(rng, uniform(rng, 5, 100),
                            Vec3(0.5 * link.length_m, uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1)));
    spec.links.push_back(link);
  }
  double arm_mass = 0;
  for (const auto& link : spec.links) arm_mass += link.body.mass_kg;
  spec.base.body = random_body(rng, mass_ratio * arm_mass,
                               Vec3(uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2)));
  return spec;
}

// A planar base with `links` links (revolute about ±z, or prismatic in-plane).
inline core::ModelSpec random_planar_spec(std::mt19937_64& rng, int links, double mass_ratio) {
  core::ModelSpec spec;
  spec.base.type = core::BaseType::Planar;
  for (int i = 0; i < links; ++i) {
    core::LinkSpec link;
    link.name = "link" + std::to_string(i);
    link.joint = (i % 3 == 2) ? core::JointType::Prismatic : core::JointType::Revolute;
    if (link.joint == core::JointType::Revolute) {
      link.axis = Vec3(0, 0, i % 2 == 0 ? 1.0 : -1.0);
    } else {
      const double angle = uniform(rng, -3, 3);
      link.axis = Vec3(std::cos(angle), std::sin(angle), 0);
    }
    link.length_m = uniform(rng, 0.3, 2.0);
    const double previous_length = i == 0 ? 0.0 : spec.links.back().length_m;
    link.origin.position = Vec3(i == 0 ? uniform(rng, -1, 1) : previous_length, uniform(rng, -0.3, 0.3), 0);
    link.origin.rotation = core::rotation_z(uniform(rng, -1, 1));
    const double mass = uniform(rng, 5, 100);
    link.body = random_body(rng, mass, Vec3(0.5 * link.length_m, uniform(rng, -0.1, 0.1), 0));
    spec.links.push_back(link);
  }
  double arm_mass = 0;
  for (const auto& link : spec.links) arm_mass += link.body.mass_kg;
  spec.base.body = random_body(rng, mass_ratio * arm_mass, Vec3(uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), 0));
  return spec;
}

inline VecX random_configuration(std::mt19937_64& rng, const core::RobotModel& model) {
  VecX q = model.neutral_configuration();
  const int nb = model.base_coords();
  for (int i = 0; i < nb; ++i) q(i) = uniform(rng, -2, 2);
  for (int i = nb; i < model.nq(); ++i) q(i) = uniform(rng, -3, 3);
  core::normalize_configuration(model, q);
  return q;
}

inline VecX random_vector(std::mt19937_64& rng, int size, double scale) {
  VecX v(size);
  for (int i = 0; i < size; ++i) v(i) = uniform(rng, -scale, scale);
  return v;
}

}  // namespace floatarm::testing
