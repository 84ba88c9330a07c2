#pragma once
// 3-D spatial vector algebra in body coordinates (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, ch. 2). Motion vectors are (ω, v), force vectors
// (n, f); v is the velocity of the body point at the frame origin. Internal to
// floatarm_core: the algorithms in rigid_body_algorithms.hpp are written once
// over this algebra and over planar_algebra.hpp.

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/robot_model.hpp"

namespace floatarm::core::detail {

struct SpatialAlgebra {
  static constexpr int kDim = 6;
  static constexpr int kMaxBaseDofs = 6;
  using Motion = Eigen::Matrix<double, 6, 1>;
  using Force = Eigen::Matrix<double, 6, 1>;
  using BaseSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxBaseDofs>;

  // Parent-to-child transform: child coordinates = E (parent coordinates), and r is
  // the child origin in parent coordinates.
  struct Transform {
    Mat3 E = Mat3::Identity();
    Vec3 r = Vec3::Zero();
  };

  // Rigid-body inertia about the frame origin: mass m, first moment h = m c,
  // rotational inertia Ī = I_c + m (|c|² 1 − c cᵀ).
  struct Inertia {
    double m = 0.0;
    Vec3 h = Vec3::Zero();
    Mat3 I = Mat3::Zero();
  };

  static Inertia body_inertia(const BodySpec& body) {
    const Vec3& c = body.com_m;
    Inertia inertia;
    inertia.m = body.mass_kg;
    inertia.h = body.mass_kg * c;
    inertia.I = body.inertia_kgm2 + body.mass_kg * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    return inertia;
  }

  static Transform joint_transform(const LinkSpec& link, double q_i) {
    const Pose pose = joint_child_pose(link, q_i);
    return Transform{pose.rotation.transpose(), pose.position};
  }

  static Motion joint_subspace(const LinkSpec& link) {
    Motion s = Motion::Zero();
    if (link.joint == JointType::Revolute) {
      s.head<3>() = link.axis;
    } else {
      s.tail<3>() = link.axis;
    }
    return s;
  }

  static Motion apply(const Transform& X, const Motion& m) {
    Motion out;
    out.head<3>() = X.E * m.head<3>();
    out.tail<3>() = X.E * (m.tail<3>() - X.r.cross(m.head<3>()));
    return out;
  }

  // Xᵀ f: a child-frame force expressed in the parent frame.
  static Force apply_transpose(const Transform& X, const Force& f) {
    Force out;
    out.tail<3>() = X.E.transpose() * f.tail<3>();
    out.head<3>() = X.E.transpose() * f.head<3>() + X.r.cross(out.tail<3>());
    return out;
  }

  static Motion cross_motion(const Motion& a, const Motion& b) {
    Motion out;
    out.head<3>() = a.head<3>().cross(b.head<3>());
    out.tail<3>() = a.head<3>().cross(b.tail<3>()) + a.tail<3>().cross(b.head<3>());
    return out;
  }

  static Force cross_force(const Motion& a, const Force& f) {
    Force out;
    out.head<3>() = a.head<3>().cross(f.head<3>()) + a.tail<3>().cross(f.tail<3>());
    out.tail<3>() = a.head<3>().cross(f.tail<3>());
    return out;
  }

  static Force multiply(const Inertia& I, const Motion& m) {
    Force out;
    out.head<3>() = I.I * m.head<3>() + I.h.cross(m.tail<3>());
    out.tail<3>() = I.m * m.tail<3>() - I.h.cross(m.head<3>());
    return out;
  }

  // Xᵀ I X: a child-frame inertia expressed about the parent origin, parent axes.
  static Inertia to_parent(const Transform& X, const Inertia& child) {
    Inertia out;
    out.m = child.m;
    const Vec3 h_rotated = X.E.transpose() * child.h;
    out.h = child.m * X.r + h_rotated;
    const Vec3 c_child = h_rotated / child.m;   // CoM relative to the child origin
    const Vec3 c_parent = out.h / child.m;      // CoM relative to the parent origin
    const Mat3 rotated = X.E.transpose() * child.I * X.E;
    out.I = rotated +
            child.m * ((c_parent.squaredNorm() - c_child.squaredNorm()) * Mat3::Identity() -
                       c_parent * c_parent.transpose() + c_child * c_child.transpose());
    return out;
  }

  static void add(Inertia& into, const Inertia& other) {
    into.m += other.m;
    into.h += other.h;
    into.I += other.I;
  }

  static double dot(const Motion& s, const Force& f) { return s.dot(f); }

  // Base body twist = S_B v_B; see robot_model.hpp for the velocity convention.
  static void base_subspace(const RobotModel& model, const Eigen::Ref<const VecX>& q,
                            BaseSubspace& S) {
    const Mat3 R = base_pose(model, q).rotation;
    if (model.planar()) {
      S.setZero(6, 3);
      S.block<3, 1>(3, 0) = R.transpose().col(0);  // Ṙ_x
      S.block<3, 1>(3, 1) = R.transpose().col(1);  // Ṙ_y
      S(2, 2) = 1.0;                               // Φ̇ about z
    } else {
      S.setZero(6, 6);
      S.block<3, 3>(3, 0) = R.transpose();            // inertial linear velocity
      S.block<3, 3>(0, 3) = Mat3::Identity();         // base-frame angular velocity
    }
  }

  // d/dt(S_B) v_B: the body twist's rate not carried by v̇_B, (0, −ω × v_body).
  static Motion base_bias(const Motion& base_twist) {
    Motion c = Motion::Zero();
    c.tail<3>() = -base_twist.head<3>().cross(base_twist.tail<3>());
    return c;
  }
};

}  // namespace floatarm::core::detail
