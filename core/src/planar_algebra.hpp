#pragma once
// Planar rigid-body algebra: the 3-D spatial algebra restricted to motion in the
// x-y plane. Motion vectors are (ω_z, v_x, v_y), force vectors (n_z, f_x, f_y).
// Same operations as SpatialAlgebra (spatial_algebra.hpp) on 3-vectors, which
// makes the paper's planar system several times faster; the tests check it
// against the spatial algebra on planar models.

#include <cmath>

#include "floatarm/core/robot_model.hpp"

namespace floatarm::core::detail {

struct PlanarAlgebra {
  static constexpr int kDim = 3;
  static constexpr int kMaxBaseDofs = 3;
  using Motion = Eigen::Vector3d;
  using Force = Eigen::Vector3d;
  using BaseSubspace = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxBaseDofs>;

  // Child coordinates = E (parent coordinates), E = rot(angle)ᵀ; r: child origin in parent.
  struct Transform {
    double cos_a = 1.0;
    double sin_a = 0.0;
    Vec2 r = Vec2::Zero();
  };

  // About the frame origin: mass, first moment h = m c, Ī = I_zz + m |c|².
  struct Inertia {
    double m = 0.0;
    Vec2 h = Vec2::Zero();
    double I = 0.0;
  };

  static Vec2 perp(const Vec2& a) { return Vec2(-a.y(), a.x()); }     // e_z × a
  static double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
  static Vec2 to_child(const Transform& X, const Vec2& a) {           // E a
    return Vec2(X.cos_a * a.x() + X.sin_a * a.y(), -X.sin_a * a.x() + X.cos_a * a.y());
  }
  static Vec2 to_parent(const Transform& X, const Vec2& a) {          // Eᵀ a
    return Vec2(X.cos_a * a.x() - X.sin_a * a.y(), X.sin_a * a.x() + X.cos_a * a.y());
  }

  static Inertia body_inertia(const BodySpec& body) {
    const Vec2 c = body.com_m.head<2>();
    return Inertia{body.mass_kg, body.mass_kg * c,
                   body.inertia_kgm2(2, 2) + body.mass_kg * c.squaredNorm()};
  }

  static Transform joint_transform(const LinkSpec& link, double q_i) {
    // Planar validation guarantees origin rotations about z and axes along ±z or in-plane,
    // so the origin's angle is read off its rotation: (cos, sin) = (R00, R10).
    const double c_o = link.origin.rotation(0, 0), s_o = link.origin.rotation(1, 0);
    Transform X;
    X.r = link.origin.position.head<2>();
    if (link.joint == JointType::Revolute) {
      const double angle = link.axis.z() * q_i;  // axis is ±e_z
      const double c = std::cos(angle), s = std::sin(angle);
      X.cos_a = c_o * c - s_o * s;  // cos(origin + angle)
      X.sin_a = s_o * c + c_o * s;
    } else {
      const Vec2 axis = link.axis.head<2>();
      X.cos_a = c_o;
      X.sin_a = s_o;
      X.r += q_i * Vec2(c_o * axis.x() - s_o * axis.y(), s_o * axis.x() + c_o * axis.y());
    }
    return X;
  }

  static Motion joint_subspace(const LinkSpec& link) {
    if (link.joint == JointType::Revolute) return Motion(link.axis.z(), 0.0, 0.0);
    return Motion(0.0, link.axis.x(), link.axis.y());
  }

  static Motion apply(const Transform& X, const Motion& m) {
    const Vec2 v = m.tail<2>() + m(0) * perp(X.r);  // velocity of the child origin
    const Vec2 v_child = to_child(X, v);
    return Motion(m(0), v_child.x(), v_child.y());
  }

  static Force apply_transpose(const Transform& X, const Force& f) {
    const Vec2 f_parent = to_parent(X, f.tail<2>());
    return Force(f(0) + cross2(X.r, f_parent), f_parent.x(), f_parent.y());
  }

  static Motion cross_motion(const Motion& a, const Motion& b) {
    const Vec2 v = a(0) * perp(b.tail<2>()) - b(0) * perp(a.tail<2>());
    return Motion(0.0, v.x(), v.y());
  }

  static Force cross_force(const Motion& a, const Force& f) {
    const Vec2 linear = a(0) * perp(f.tail<2>());
    return Force(cross2(a.tail<2>(), f.tail<2>()), linear.x(), linear.y());
  }

  static Force multiply(const Inertia& I, const Motion& m) {
    const Vec2 linear = I.m * m.tail<2>() + m(0) * perp(I.h);
    return Force(I.I * m(0) + cross2(I.h, m.tail<2>()), linear.x(), linear.y());
  }

  static Inertia to_parent(const Transform& X, const Inertia& child) {
    Inertia out;
    out.m = child.m;
    out.h = child.m * X.r + to_parent(X, child.h);
    // Parallel axes: Ī_parent = I_c + m |c_parent|², I_c = Ī_child − |h_child|²/m.
    out.I = child.I - child.h.squaredNorm() / child.m + out.h.squaredNorm() / child.m;
    return out;
  }

  static void add(Inertia& into, const Inertia& other) {
    into.m += other.m;
    into.h += other.h;
    into.I += other.I;
  }

  static double dot(const Motion& s, const Force& f) { return s.dot(f); }

  static void base_subspace(const RobotModel&, const Eigen::Ref<const VecX>& q, BaseSubspace& S) {
    const double c = std::cos(q(2)), s = std::sin(q(2));
    S.setZero(3, 3);
    S(1, 0) = c;   // Ṙ_x in base coordinates: Rᵀ e_x = (c, −s)
    S(2, 0) = -s;
    S(1, 1) = s;   // Ṙ_y: Rᵀ e_y = (s, c)
    S(2, 1) = c;
    S(0, 2) = 1.0; // Φ̇
  }

  static Motion base_bias(const Motion& base_twist) {
    const Vec2 c = -base_twist(0) * perp(base_twist.tail<2>());
    return Motion(0.0, c.x(), c.y());
  }
};

}  // namespace floatarm::core::detail
