#include "floatarm/core/robot_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {
namespace {

bool finite(const auto& matrix) { return matrix.allFinite(); }

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw SpecError(field, message);
}

void validate_scalar_positive(double value, const std::string& field) {
  require(std::isfinite(value), field, "must be a finite number");
  require(value > 0.0, field, "must be > 0");
}

void validate_body(const BodySpec& body, const std::string& field, bool check_triangle) {
  validate_scalar_positive(body.mass_kg, field + ".mass_kg");
  require(finite(body.com_m), field + ".com_m", "must be finite");
  const Mat3& inertia = body.inertia_kgm2;
  const std::string inertia_field = field + ".inertia_kgm2";
  require(finite(inertia), inertia_field, "must be finite");
  const double scale = inertia.cwiseAbs().maxCoeff();
  require((inertia - inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale, inertia_field,
          "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(inertia, Eigen::EigenvaluesOnly);
  const Vec3 moments = eigen.eigenvalues();
  require(moments.minCoeff() > 0.0, inertia_field, "must be positive definite");
  if (check_triangle) {
    // Principal moments of a real body obey I_a + I_b >= I_c (a thin plate sits on the limit).
    const double slack = 1e-9 * moments.maxCoeff();
    require(moments(0) + moments(1) + slack >= moments(2), inertia_field,
            "principal moments violate the triangle inequality (not a physical body)");
  }
}

void validate_pose(const Pose& pose, const std::string& field) {
  require(finite(pose.position), field + ".position", "must be finite");
  require(finite(pose.rotation), field + ".rotation", "must be finite");
  const Mat3 should_be_identity = pose.rotation.transpose() * pose.rotation;
  require((should_be_identity - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
              pose.rotation.determinant() > 0.0,
          field + ".rotation", "must be a proper rotation (orthonormal, determinant +1)");
}

void validate_limits(const JointLimits& limits, const std::string& field) {
  require(!std::isnan(limits.position_min), field + ".position_min", "must be a number");
  require(!std::isnan(limits.position_max), field + ".position_max", "must be a number");
  require(limits.position_min < limits.position_max, field + ".position_min",
          "must be < position_max");
  require(!std::isnan(limits.velocity_max) && limits.velocity_max > 0.0,
          field + ".velocity_max", "must be > 0");
  require(!std::isnan(limits.torque_max) && limits.torque_max > 0.0, field + ".torque_max",
          "must be > 0");
}

void validate_planar_link(const LinkSpec& link, const std::string& field) {
  constexpr double kTol = 1e-12;
  if (link.joint == JointType::Revolute) {
    require(std::abs(link.axis.x()) < kTol && std::abs(link.axis.y()) < kTol, field + ".axis",
            "a revolute joint on a planar base must turn about the z axis");
  } else {
    require(std::abs(link.axis.z()) < kTol, field + ".axis",
            "a prismatic joint on a planar base must slide in the x-y plane");
  }
  require(std::abs(link.origin.position.z()) < kTol, field + ".origin.position",
          "must have z = 0 on a planar base");
  require((link.origin.rotation * Vec3::UnitZ() - Vec3::UnitZ()).norm() < 1e-9,
          field + ".origin.rotation", "must be a rotation about z on a planar base");
}

// Inertia joint i moves with all joints at zero and the base fixed (see header).
std::vector<double> compute_nominal_joint_inertia(const RobotModel& model) {
  const std::vector<Pose> poses = link_world_poses(model, model.neutral_configuration());
  std::vector<double> inertia(static_cast<std::size_t>(model.num_links()), 0.0);
  for (int i = 0; i < model.num_links(); ++i) {
    const LinkSpec& joint_link = model.link(i);
    const Pose& parent = poses[static_cast<std::size_t>(i)];  // poses[0] is the base
    const Pose joint_frame = parent.compose(joint_link.origin);
    const Vec3 axis = joint_frame.rotation * joint_link.axis;
    double sum = 0.0;
    for (int j = i; j < model.num_links(); ++j) {
      const BodySpec& body = model.link(j).body;
      const Pose& pose = poses[static_cast<std::size_t>(j + 1)];
      if (joint_link.joint == JointType::Prismatic) {
        sum += body.mass_kg;
        continue;
      }
      const Mat3 inertia_world = pose.rotation * body.inertia_kgm2 * pose.rotation.transpose();
      const Vec3 com_offset = pose.transform_point(body.com_m) - joint_frame.position;
      const Vec3 perpendicular = com_offset - axis * axis.dot(com_offset);
      sum += axis.dot(inertia_world * axis) + body.mass_kg * perpendicular.squaredNorm();
    }
    inertia[static_cast<std::size_t>(i)] = sum;
  }
  return inertia;
}

}  // namespace

BodySpec solid_bar(double mass_kg, double length_m) {
  BodySpec body;
  body.mass_kg = mass_kg;
  body.com_m = Vec3(0.5 * length_m, 0.0, 0.0);
  const double transverse = mass_kg * length_m * length_m / 12.0;
  body.inertia_kgm2 = Vec3(1e-6 * transverse, transverse, transverse).asDiagonal();
  return body;
}

BodySpec square_plate(double mass_kg, double side_m) {
  BodySpec body;
  body.mass_kg = mass_kg;
  body.com_m = Vec3::Zero();
  const double in_plane = mass_kg * side_m * side_m / 12.0;
  body.inertia_kgm2 = Vec3(in_plane, in_plane, 2.0 * in_plane).asDiagonal();
  return body;
}

void validate_model_spec(const ModelSpec& spec) {
  const bool spatial = spec.base.type == BaseType::Spatial;
  validate_body(spec.base.body, "base.body", spatial);
  require(!spec.links.empty(), "links", "the arm needs at least one link");
  require(static_cast<int>(spec.links.size()) <= kMaxLinks, "links",
          "at most " + std::to_string(kMaxLinks) + " links are supported");
  double arm_length = 0.0;
  for (std::size_t i = 0; i < spec.links.size(); ++i) {
    const LinkSpec& link = spec.links[i];
    const std::string field = "links[" + std::to_string(i) + "]";
    require(finite(link.axis), field + ".axis", "must be finite");
    require(link.axis.norm() > 1e-9, field + ".axis", "must not be a zero-length vector");
    validate_pose(link.origin, field + ".origin");
    require(std::isfinite(link.length_m) && link.length_m >= 0.0, field + ".length_m",
            "must be a finite number >= 0");
    validate_body(link.body, field + ".body", spatial);
    validate_limits(link.limits, field + ".limits");
    if (!spatial) validate_planar_link(link, field);
    arm_length += link.length_m;
  }
  require(arm_length > 0.0, "links", "the total arm length must be > 0");
}

RobotModel::RobotModel(const ModelSpec& spec) : spec_(spec) {
  validate_model_spec(spec_);
  for (LinkSpec& link : spec_.links) link.axis.normalize();
  arm_mass_kg_ = 0.0;
  arm_length_m_ = 0.0;
  for (const LinkSpec& link : spec_.links) {
    arm_mass_kg_ += link.body.mass_kg;
    arm_length_m_ += link.length_m;
  }
  total_mass_kg_ = arm_mass_kg_ + spec_.base.body.mass_kg;
  nominal_joint_inertia_ = compute_nominal_joint_inertia(*this);
}

VecX RobotModel::neutral_configuration() const {
  VecX q = VecX::Zero(nq());
  if (!planar()) q(3) = 1.0;  // quaternion w
  return q;
}

}  // namespace floatarm::core
