#pragma once
// The recursive algorithms for a free-floating base with a serial arm, written
// once over an algebra (SpatialAlgebra or PlanarAlgebra):
//   - recursive Newton–Euler (RNEA): τ = M(q) v̇ + N(q, v)   (paper eq 14)
//   - composite-rigid-body (CRBA): the joint-space mass matrix M(q)
// after Featherstone (2008), ch. 5–6 and 9 (floating base). Body 0 is the base,
// body i (1..n) is link i−1. The base enters through its velocity map S_B
// (body twist = S_B v_B) and the bias c_B = (d/dt S_B) v_B. No gravity and no
// external forces act (paper §2: "we assume no gravity").

#include <array>
#include <cstddef>

#include "floatarm/core/robot_model.hpp"

namespace floatarm::core::detail {

template <class A>
struct AlgorithmData {
  using Motion = typename A::Motion;
  using Force = typename A::Force;
  using Inertia = typename A::Inertia;
  using Transform = typename A::Transform;
  static constexpr std::size_t kBodies = kMaxLinks + 1;

  explicit AlgorithmData(const RobotModel& model)
      : planar_base(model.planar()),
        base_dofs(model.base_dofs()),
        base_coords(model.base_coords()) {
    S.fill(Motion::Zero());
    v.fill(Motion::Zero());
    a.fill(Motion::Zero());
    f.fill(Force::Zero());
    inertia[0] = A::body_inertia(model.base_body());
    for (int i = 0; i < model.num_links(); ++i) {
      const auto k = static_cast<std::size_t>(i + 1);
      joint[k] = A::joint_constants(model.link(i));
      S[k] = joint[k].S;
      inertia[k] = A::body_inertia(model.link(i).body);
    }
  }

  // Fixed capacity (kMaxLinks + 1 bodies), so a workspace is one allocation; only
  // the first num_links() + 1 entries are used.
  bool planar_base;
  int base_dofs, base_coords;
  std::array<typename A::Joint, kBodies> joint;  // [i] link i−1's joint constants (i ≥ 1)
  std::array<Transform, kBodies> X;        // [i] parent → body i (i ≥ 1), from q
  std::array<Motion, kBodies> S;           // [i] joint motion subspace, body i coordinates (constant)
  std::array<Inertia, kBodies> inertia;    // [i] body inertia about its frame origin (constant)
  std::array<Inertia, kBodies> composite;  // [i] inertia of bodies i..n (CRBA)
  std::array<Motion, kBodies> v, a;        // body twists and accelerations, body coordinates
  std::array<Force, kBodies> f;            // net force transmitted into body i from its parent side
  typename A::BaseSubspace S_B;            // base velocity map (kDim x base dofs)
};

// S_B v_B as a sum of fixed-size columns (a dynamic product would go through GEMV).
template <class A, class Vector>
typename A::Motion base_twist(const AlgorithmData<A>& d, const Vector& v, int nb) {
  typename A::Motion twist = A::Motion::Zero();
  for (int b = 0; b < nb; ++b) twist += d.S_B.col(b) * v(b);
  return twist;
}

// Joint transforms X_i(q) and the base velocity map S_B(q).
template <class A>
void update_kinematics(const RobotModel& model, AlgorithmData<A>& d, const Eigen::Ref<const VecX>& q) {
  A::base_subspace(model, q, d.S_B);
  const int first_joint = model.base_coords();
  for (int i = 0; i < model.num_links(); ++i) {
    const auto k = static_cast<std::size_t>(i + 1);
    d.X[k] = A::joint_transform(d.joint[k], q(first_joint + i));
  }
}

// Body twists v_i from v (needs update_kinematics first).
template <class A>
void update_velocities(const RobotModel& model, AlgorithmData<A>& d, const Eigen::Ref<const VecX>& v) {
  const int nb = model.base_dofs();
  d.v[0] = base_twist(d, v, nb);
  for (int i = 1; i <= model.num_links(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.v[k] = A::apply(d.X[k], d.v[k - 1]) + d.S[k] * v(nb + i - 1);
  }
}

// RNEA (needs update_kinematics). `vdot` may be null for v̇ = 0, which gives the
// bias forces N(q, v). Writes the generalised forces (nv) into `tau`.
template <class A>
void inverse_dynamics(const RobotModel& model, AlgorithmData<A>& d, const Eigen::Ref<const VecX>& v,
                      const VecX* vdot, VecX& tau) {
  const int nb = model.base_dofs();
  const int n = model.num_links();
  d.v[0] = base_twist(d, v, nb);
  d.a[0] = A::base_bias(d.v[0]);
  if (vdot != nullptr) d.a[0] += base_twist(d, *vdot, nb);
  d.f[0] = A::multiply(d.inertia[0], d.a[0]) +
           A::cross_force(d.v[0], A::multiply(d.inertia[0], d.v[0]));
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const typename A::Motion joint_twist = d.S[k] * v(nb + i - 1);
    d.v[k] = A::apply(d.X[k], d.v[k - 1]) + joint_twist;
    d.a[k] = A::apply(d.X[k], d.a[k - 1]) + A::cross_motion(d.v[k], joint_twist);
    if (vdot != nullptr) d.a[k] += d.S[k] * (*vdot)(nb + i - 1);
    d.f[k] = A::multiply(d.inertia[k], d.a[k]) +
             A::cross_force(d.v[k], A::multiply(d.inertia[k], d.v[k]));
  }
  for (int i = n; i >= 1; --i) {
    const auto k = static_cast<std::size_t>(i);
    tau(nb + i - 1) = A::dot(d.S[k], d.f[k]);
    d.f[k - 1] += A::apply_transpose(d.X[k], d.f[k]);
  }
  for (int b = 0; b < nb; ++b) tau(b) = d.S_B.col(b).dot(d.f[0]);
}

// CRBA (needs update_kinematics): writes the full symmetric M(q) (nv x nv).
template <class A>
void mass_matrix(const RobotModel& model, AlgorithmData<A>& d, MatX& M) {
  const int nb = model.base_dofs();
  const int n = model.num_links();
  for (int i = 0; i <= n; ++i) d.composite[static_cast<std::size_t>(i)] = d.inertia[static_cast<std::size_t>(i)];
  for (int i = n; i >= 1; --i) {
    const auto k = static_cast<std::size_t>(i);
    A::add(d.composite[k - 1], A::to_parent(d.X[k], d.composite[k]));
  }
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    typename A::Force F = A::multiply(d.composite[k], d.S[k]);
    const int row = nb + i - 1;
    M(row, row) = A::dot(d.S[k], F);
    for (int j = i; j > 1; --j) {
      F = A::apply_transpose(d.X[static_cast<std::size_t>(j)], F);
      const int col = nb + j - 2;
      M(row, col) = M(col, row) = A::dot(d.S[static_cast<std::size_t>(j - 1)], F);
    }
    F = A::apply_transpose(d.X[1], F);  // into the base frame
    for (int b = 0; b < nb; ++b) {
      M(row, b) = M(b, row) = d.S_B.col(b).dot(F);
    }
  }
  for (int b = 0; b < nb; ++b) {
    const typename A::Force F = A::multiply(d.composite[0], d.S_B.col(b));
    for (int c = 0; c <= b; ++c) M(b, c) = M(c, b) = d.S_B.col(c).dot(F);
  }
}

}  // namespace floatarm::core::detail
