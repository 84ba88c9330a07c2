#pragma once
// Planar rigid-body algebra: the 3-D spatial algebra restricted to motion in the
// x-y plane. Motion vectors are (ω_z, v_x, v_y), force vectors (n_z, f_x, f_y).
// Same operations as SpatialAlgebra (spatial_algebra.hpp) on 3-vectors, which
// makes the paper's planar system several times faster; the tests check it
// against the spatial algebra on planar models.

#include <array>
#include <cmath>
#include <cstddef>

#include "floatarm/core/robot_model.hpp"
#include "sincos.hpp"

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

  // What joint_transform needs of a link, read once from the model (the
  // Workspace holds it): no LinkSpec lookups in the recursions.
  struct Joint {
    bool revolute = true;
    double axis_z = 1.0;          // revolute: the axis is ±e_z
    double cos_o = 1.0;           // origin rotation about z: (cos, sin) = (R00, R10)
    double sin_o = 0.0;
    // (cos, sin) of origin + k·π/2, k = 0..3: the origin rotation composed with
    // the quadrant of the joint angle (exact: a swap and signs of cos_o, sin_o).
    std::array<double, 4> cos_ok{}, sin_ok{};
    Vec2 r_o = Vec2::Zero();      // origin position in the parent
    Vec2 slide = Vec2::Zero();    // prismatic: the axis in parent coordinates, O·axis
    Motion S = Motion::Zero();    // motion subspace in child coordinates
  };

  static Joint joint_constants(const LinkSpec& link) {
    // Planar validation guarantees origin rotations about z and axes along ±z or in-plane,
    // so the origin's angle is read off its rotation.
    Joint j;
    j.revolute = link.joint == JointType::Revolute;
    j.axis_z = link.axis.z();
    j.cos_o = link.origin.rotation(0, 0);
    j.sin_o = link.origin.rotation(1, 0);
    for (int k = 0; k < 4; ++k) {  // each quarter turn: (c, s) -> (−s, c)
      const double c = k == 0 ? j.cos_o : (k == 1 ? -j.sin_o : (k == 2 ? -j.cos_o : j.sin_o));
      const double s = k == 0 ? j.sin_o : (k == 1 ? j.cos_o : (k == 2 ? -j.sin_o : -j.cos_o));
      j.cos_ok[static_cast<std::size_t>(k)] = c;
      j.sin_ok[static_cast<std::size_t>(k)] = s;
    }
    j.r_o = link.origin.position.head<2>();
    const Vec2 axis = link.axis.head<2>();
    j.slide = Vec2(j.cos_o * axis.x() - j.sin_o * axis.y(),  // O·axis
                   j.sin_o * axis.x() + j.cos_o * axis.y());
    j.S = joint_subspace(link);
    return j;
  }

  static Transform joint_transform(const Joint& j, double q_i) {
    Transform X;
    X.r = j.r_o;
    if (j.revolute) {
      const SinCos angle = sincos(j.axis_z * q_i);
      X.cos_a = j.cos_o * angle.cos - j.sin_o * angle.sin;  // cos(origin + angle)
      X.sin_a = j.sin_o * angle.cos + j.cos_o * angle.sin;
    } else {
      X.cos_a = j.cos_o;
      X.sin_a = j.sin_o;
      X.r += q_i * j.slide;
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
    const SinCos angle = sincos(q(2));
    const double c = angle.cos, s = angle.sin;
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
