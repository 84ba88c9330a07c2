#pragma once
// 3-D spatial vector algebra in body coordinates (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, ch. 2). Motion vectors are (ω, v), force vectors
// (n, f); v is the velocity of the body point at the frame origin. Internal to
// floatarm_core: the algorithms in rigid_body_algorithms.hpp are written once
// over this algebra and over planar_algebra.hpp.

#include <cmath>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/robot_model.hpp"
#include "sincos.hpp"
#include "small_cholesky.hpp"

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

  static Mat3 skew(const Vec3& a) {
    Mat3 K;
    K << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    return K;
  }

  // What joint_transform needs of a link, read once from the model (the
  // Workspace holds it). For a revolute joint about the unit axis a with
  // K = skew(a), the child rotation is O·exp(q K) = O + sin q·(O K) + (1 − cos q)·(O K²)
  // (Rodrigues), so E = Rᵀ is 18 multiply-adds on the three stored transposes.
  struct Joint {
    bool revolute = true;
    Mat3 E0 = Mat3::Identity();  // Oᵀ
    Mat3 E1 = Mat3::Zero();      // (O K)ᵀ
    Mat3 E2 = Mat3::Zero();      // (O K²)ᵀ
    Vec3 r_o = Vec3::Zero();     // origin position in the parent
    Vec3 slide = Vec3::Zero();   // prismatic: the axis in parent coordinates, O·a
    Motion S = Motion::Zero();   // motion subspace in child coordinates
  };

  static Joint joint_constants(const LinkSpec& link) {
    Joint j;
    const Mat3& O = link.origin.rotation;
    const Mat3 K = skew(link.axis);
    j.revolute = link.joint == JointType::Revolute;
    j.E0 = O.transpose();
    j.E1 = (O * K).transpose();
    j.E2 = (O * K * K).transpose();
    j.r_o = link.origin.position;
    j.slide = O * link.axis;
    j.S = joint_subspace(link);
    return j;
  }

  static Transform joint_transform(const Joint& j, double q_i) {
    Transform X;
    if (j.revolute) {
      const SinCos angle = sincos(q_i);
      X.E = j.E0 + angle.sin * j.E1 + (1.0 - angle.cos) * j.E2;
      X.r = j.r_o;
    } else {
      X.E = j.E0;
      X.r = j.r_o + q_i * j.slide;
    }
    return X;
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

  // ---- articulated-body algorithm (articulated_body.hpp) ----

  // An articulated-body inertia [A B; Bᵀ C] (angular, linear), A and C symmetric:
  // (n, f) = (A ω + B v, Bᵀ ω + C v). A rigid body is A = Ī, B = h×, C = m 1.
  struct ArticulatedInertia {
    Mat3 A = Mat3::Zero();
    Mat3 B = Mat3::Zero();
    Mat3 C = Mat3::Zero();
  };

  static ArticulatedInertia articulated(const Inertia& I) {
    return ArticulatedInertia{I.I, skew(I.h), I.m * Mat3::Identity()};
  }

  static Force multiply(const ArticulatedInertia& I, const Motion& m) {
    Force out;
    out.head<3>() = I.A * m.head<3>() + I.B * m.tail<3>();
    out.tail<3>() = I.B.transpose() * m.head<3>() + I.C * m.tail<3>();
    return out;
  }

  // I − w Uᵀ with w = U / D: the inertia the parent feels through the joint.
  static void subtract_outer(ArticulatedInertia& I, const Force& w, const Force& U) {
    I.A.noalias() -= w.head<3>() * U.head<3>().transpose();
    I.B.noalias() -= w.head<3>() * U.tail<3>().transpose();
    I.C.noalias() -= w.tail<3>() * U.tail<3>().transpose();
  }

  static void add(ArticulatedInertia& into, const ArticulatedInertia& other) {
    into.A += other.A;
    into.B += other.B;
    into.C += other.C;
  }

  // Xᵀ I X with X = [E 0; −E r× E]: rotate each block (A' = Eᵀ A E, ...) and
  // then translate, B'' = B' + r× C', A'' = A' + r× B'ᵀ − B'' r× (C'' = C').
  static ArticulatedInertia to_parent(const Transform& X, const ArticulatedInertia& I) {
    const Mat3 Et = X.E.transpose();
    const Mat3 A1 = Et * (I.A * X.E);
    const Mat3 B1 = Et * (I.B * X.E);
    const Mat3 C1 = Et * (I.C * X.E);
    const Mat3 rx = skew(X.r);
    ArticulatedInertia out;
    out.C = C1;
    out.B = B1 + rx * C1;
    out.A = A1 + rx * B1.transpose() - out.B * rx;
    return out;
  }

  // The base orientation R (base frame in the inertial frame) from the
  // quaternion, or from Φ for a planar base.
  struct BaseFrame {
    Mat3 R = Mat3::Identity();
    bool planar = false;
  };
  static BaseFrame base_frame(bool planar, const double* q) {
    if (planar) return BaseFrame{rotation_z(q[2]), true};
    return BaseFrame{Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix(), false};
  }

  // S_B v_B: (ω, Rᵀ Ṙ), with ω = Φ̇ e_z and Ṙ = (Ṙ_x, Ṙ_y, 0) for a planar base.
  static Motion base_twist(const BaseFrame& B, const double* v) {
    Motion twist;
    if (B.planar) {
      twist.head<3>() = Vec3(0.0, 0.0, v[2]);
      twist.tail<3>() = B.R.transpose() * Vec3(v[0], v[1], 0.0);
    } else {
      twist.head<3>() = Eigen::Map<const Vec3>(v + 3);
      twist.tail<3>() = B.R.transpose() * Eigen::Map<const Vec3>(v);
    }
    return twist;
  }

  // The base of the articulated-body algorithm (I a_0 + p = 0), writing v̇_B and a_0.
  // Free base: a_0 = −I⁻¹ p (6x6, SPD), v̇_B = S_B⁻¹ (a_0 − c_B), that is
  // R̈ = R (a_lin + ω × v_lin), ω̇ = α. Planar base (S_B is 6x3): the base is a
  // 3-DOF joint, (S_Bᵀ I S_B) v̇_B = −S_Bᵀ (p + I c_B), a_0 = S_B v̇_B + c_B.
  // False if the system is not positive definite.
  static bool solve_base(const BaseFrame& B, const ArticulatedInertia& I, const Force& p,
                         const Motion& twist, Motion& a, double* vdot) {
    if (!B.planar) {
      Eigen::Matrix<double, 6, 6> L;
      L.topLeftCorner<3, 3>() = I.A;
      L.bottomLeftCorner<3, 3>() = I.B.transpose();
      L.bottomRightCorner<3, 3>() = I.C;
      a = -p;
      const bool ok = cholesky_solve_in_place<6>(L, a);
      Eigen::Map<Vec3> base_linear(vdot), base_angular(vdot + 3);
      base_linear = B.R * (a.tail<3>() + twist.head<3>().cross(twist.tail<3>()));
      base_angular = a.head<3>();
      return ok;
    }
    Eigen::Matrix<double, 6, 3> S = Eigen::Matrix<double, 6, 3>::Zero();
    S.block<3, 1>(3, 0) = B.R.transpose().col(0);  // Ṙ_x
    S.block<3, 1>(3, 1) = B.R.transpose().col(1);  // Ṙ_y
    S(2, 2) = 1.0;                                 // Φ̇
    const Motion c = base_bias(twist);
    Eigen::Matrix<double, 6, 3> IS;
    for (int j = 0; j < 3; ++j) IS.col(j) = multiply(I, Motion(S.col(j)));
    Eigen::Matrix3d L = S.transpose() * IS;
    Vec3 x = -S.transpose() * (p + multiply(I, c));
    const bool ok = cholesky_solve_in_place<3>(L, x);
    a = S * x + c;
    Eigen::Map<Vec3> base(vdot);
    base = x;
    return ok;
  }
};

}  // namespace floatarm::core::detail
