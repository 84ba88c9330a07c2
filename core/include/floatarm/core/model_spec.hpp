#pragma once
// Plain-data description of a free-floating base with a serial arm. A spec is
// what a user writes; RobotModel (robot_model.hpp) validates it once and is
// immutable afterwards.

#include <limits>
#include <string>
#include <vector>

#include "floatarm/core/types.hpp"

namespace floatarm::core {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Planar: the base moves in the inertial x-y plane, q_base = [R_x, R_y, Φ] (paper eq 15).
// Spatial: 6 DOF, q_base = [R_x, R_y, R_z, quaternion w, x, y, z] (no Euler-angle singularity).
enum class BaseType { Planar, Spatial };

enum class JointType { Revolute, Prismatic };

// Mass properties of one rigid body, in the body's own frame.
struct BodySpec {
  double mass_kg = 1.0;
  Vec3 com_m = Vec3::Zero();                    // centre of mass in the body frame
  Mat3 inertia_kgm2 = Mat3::Identity();         // about the centre of mass, body axes
};

struct JointLimits {
  double position_min = -kInfinity;  // rad (revolute) or m (prismatic)
  double position_max = kInfinity;
  double velocity_max = kInfinity;   // rad/s or m/s, > 0
  double torque_max = kInfinity;     // N·m or N, > 0
};

// One link and the joint that drives it (between its parent and itself).
// Frames: the joint frame sits at `origin` in the parent's frame (the base frame
// for link 0, the previous link's frame otherwise) when q = 0. A revolute joint
// rotates the link frame about `axis`, a prismatic one translates it along
// `axis`; the axis is given in the joint frame. The link extends `length_m` along
// its own x axis; the end-effector is the far end of the last link.
struct LinkSpec {
  std::string name;
  JointType joint = JointType::Revolute;
  Vec3 axis = Vec3::UnitZ();
  Pose origin;
  double length_m = 1.0;
  BodySpec body;
  JointLimits limits;
};

struct BaseSpec {
  BaseType type = BaseType::Planar;
  BodySpec body;  // com_m is the base centre of mass in the base frame (zero: frame at the CoM)
};

struct ModelSpec {
  BaseSpec base;
  std::vector<LinkSpec> links;
};

// Mass properties of a solid slender bar of `length_m` along x from its frame
// origin (the paper's links, §8.1): CoM at the middle, m·l²/12 about y and z.
// The axial moment is a thin-rod limit; a tiny positive value keeps the 3-D
// inertia positive definite (it never enters planar dynamics).
BodySpec solid_bar(double mass_kg, double length_m);

// Mass properties of a thin square plate of side `side_m` in the x-y plane,
// centred on its frame origin (the paper's 2 m x 2 m base): m·(a²+a²)/12 about z.
BodySpec square_plate(double mass_kg, double side_m);

}  // namespace floatarm::core
