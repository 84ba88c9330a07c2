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
    Vec3 axis = Vec3::UnitZ();   // the unit axis a in child coordinates
    Motion S = Motion::Zero();   // motion subspace in child coordinates: (a, 0) or (0, a)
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
    j.axis = link.axis;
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

  // The joint's subspace S is half zero, (a, 0) revolute or (0, a) prismatic;
  // these use it instead of 6-vector products.

  // I S: (A a, Bᵀ a) or (B a, C a).
  static Force times_subspace(const ArticulatedInertia& I, const Joint& j) {
    Force U;
    if (j.revolute) {
      U.head<3>() = I.A * j.axis;
      U.tail<3>() = I.B.transpose() * j.axis;
    } else {
      U.head<3>() = I.B * j.axis;
      U.tail<3>() = I.C * j.axis;
    }
    return U;
  }

  // Sᵀ f.
  static double subspace_dot(const Joint& j, const Force& f) {
    return j.revolute ? j.axis.dot(f.head<3>()) : j.axis.dot(f.tail<3>());
  }

  // m + S x.
  static void add_subspace(const Joint& j, double x, Motion& m) {
    if (j.revolute) {
      m.head<3>() += x * j.axis;
    } else {
      m.tail<3>() += x * j.axis;
    }
  }

  // v × (S q̇): (ω × w, v × w) for w = a q̇ revolute, (0, ω × w) prismatic.
  static Motion cross_subspace(const Motion& v, const Joint& j, double qd) {
    const Vec3 w = qd * j.axis;
    Motion out;
    if (j.revolute) {
      out.head<3>() = v.head<3>().cross(w);
      out.tail<3>() = v.tail<3>().cross(w);
    } else {
      out.head<3>().setZero();
      out.tail<3>() = v.head<3>().cross(w);
    }
    return out;
  }

  // I − w Uᵀ with w = U / D: the inertia the parent feels through the joint.
  // A and C stay exactly symmetric (upper triangle computed, then mirrored).
  // w and U are copied first: as references they might alias I, and the
  // compiler would reload them after every store.
  static void subtract_outer(ArticulatedInertia& I, const Force& w_in, const Force& U_in) {
    double w[6], U[6];
    for (int k = 0; k < 6; ++k) {
      w[k] = w_in(k);
      U[k] = U_in(k);
    }
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r <= c; ++r) {
        I.A(r, c) -= w[r] * U[c];
        I.C(r, c) -= w[3 + r] * U[3 + c];
      }
      for (int r = 0; r < 3; ++r) I.B(r, c) -= w[r] * U[3 + c];
    }
    for (int c = 0; c < 3; ++c) {
      for (int r = c + 1; r < 3; ++r) {
        I.A(r, c) = I.A(c, r);
        I.C(r, c) = I.C(c, r);
      }
    }
  }

  // parent += Xᵀ I X, with X = [E 0; −E r× E]: rotate each block (A' = Eᵀ A E,
  // ...) and then translate, B'' = B' + r× C', A'' = A' + r× B'ᵀ − B'' r×
  // (C'' = C'). Written out in scalars, with E held in registers: the symmetric
  // blocks are rotated as symmetric (six entries), r× is applied as cross
  // products, and the result goes straight into the parent's sum (written
  // last, since `parent` might alias the inputs as far as the compiler knows).
  static void add_to_parent(const Transform& X, const ArticulatedInertia& I,
                            ArticulatedInertia& parent) {
    const double e00 = X.E(0, 0), e01 = X.E(0, 1), e02 = X.E(0, 2);
    const double e10 = X.E(1, 0), e11 = X.E(1, 1), e12 = X.E(1, 2);
    const double e20 = X.E(2, 0), e21 = X.E(2, 1), e22 = X.E(2, 2);
    const double rx = X.r.x(), ry = X.r.y(), rz = X.r.z();
    // (M E)(i, ·) = M(i, ·) E, row by row.
    auto times_E = [&](const Mat3& M, double out[3][3]) {
      for (int i = 0; i < 3; ++i) {
        const double m0 = M(i, 0), m1 = M(i, 1), m2 = M(i, 2);
        out[i][0] = m0 * e00 + m1 * e10 + m2 * e20;
        out[i][1] = m0 * e01 + m1 * e11 + m2 * e21;
        out[i][2] = m0 * e02 + m1 * e12 + m2 * e22;
      }
    };
    // (Eᵀ N)(i, j) = E(·, i) · N(·, j), column by column; `upper`: i <= j only.
    auto Et_times = [&](const double N[3][3], double out[3][3], bool upper) {
      for (int j = 0; j < 3; ++j) {
        const double n0 = N[0][j], n1 = N[1][j], n2 = N[2][j];
        out[0][j] = e00 * n0 + e10 * n1 + e20 * n2;
        if (!upper || j >= 1) out[1][j] = e01 * n0 + e11 * n1 + e21 * n2;
        if (!upper || j >= 2) out[2][j] = e02 * n0 + e12 * n1 + e22 * n2;
      }
    };
    double T[3][3], A1[3][3], B1[3][3], C1[3][3];
    times_E(I.A, T);
    Et_times(T, A1, true);
    times_E(I.B, T);
    Et_times(T, B1, false);
    times_E(I.C, T);
    Et_times(T, C1, true);
    C1[1][0] = C1[0][1];
    C1[2][0] = C1[0][2];
    C1[2][1] = C1[1][2];
    double B2[3][3];  // B'' = B' + r× C', column j: r × C'_j
    for (int j = 0; j < 3; ++j) {
      B2[0][j] = B1[0][j] + (ry * C1[2][j] - rz * C1[1][j]);
      B2[1][j] = B1[1][j] + (rz * C1[0][j] - rx * C1[2][j]);
      B2[2][j] = B1[2][j] + (rx * C1[1][j] - ry * C1[0][j]);
    }
    // A'' = A' + N − P with N = r× B'ᵀ (column j: r × row j of B') and
    // P = B'' r× (row j: row j of B'' × r); upper triangle, it is symmetric.
    double N[3][3], P[3][3];
    for (int j = 0; j < 3; ++j) {
      const double b0 = B1[j][0], b1 = B1[j][1], b2 = B1[j][2];
      N[0][j] = ry * b2 - rz * b1;
      N[1][j] = rz * b0 - rx * b2;
      N[2][j] = rx * b1 - ry * b0;
      const double m0 = B2[j][0], m1 = B2[j][1], m2 = B2[j][2];
      P[j][0] = m1 * rz - m2 * ry;
      P[j][1] = m2 * rx - m0 * rz;
      P[j][2] = m0 * ry - m1 * rx;
    }
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i <= j; ++i) {
        const double a = A1[i][j] + (N[i][j] - P[i][j]);
        parent.A(i, j) += a;
        if (i != j) parent.A(j, i) += a;
      }
      for (int i = 0; i < 3; ++i) {
        parent.B(i, j) += B2[i][j];
        parent.C(i, j) += C1[i][j];
      }
    }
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
      const bool ok = ldlt_solve<6>(L, a);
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
