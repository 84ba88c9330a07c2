#pragma once
// Free-floating forward dynamics by the articulated-body algorithm (ABA),
// Featherstone (2008), ch. 7, with the floating base of ch. 9.3: O(n), no mass
// matrix, no factorisation of an nv x nv system. Written over an algebra like
// the RNEA and CRBA of rigid_body_algorithms.hpp; SpatialAlgebra provides the
// articulated-inertia operations (planar or spatial base). The planar algebra's
// hot path has its own scalar version, articulated_body_planar.hpp. Both are
// cross-checked against CRBA + RNEA + Cholesky (tests/core/articulated_body_test.cpp).
//
// Body 0 is the base, a 3- (planar) or 6-DOF (spatial) "joint" whose body twist
// is S_B v_B. The base is solved from its articulated inertia, I^A_0 a_0 = −p^A_0
// (no external force), and its generalised acceleration recovered as
// v̇_B = S_B⁻¹ (a_0 − c_B), c_B = (d/dt S_B) v_B.

#include <array>
#include <cstddef>
#include <limits>

#include "rigid_body_algorithms.hpp"

namespace floatarm::core::detail {

// Per-body scratch of one ABA call.
template <class A>
struct ArticulatedBody {
  typename A::Transform X;           // parent → body
  typename A::Motion v, c, a;        // twist, velocity-product acceleration, acceleration
  typename A::ArticulatedInertia I;  // articulated inertia I^A (projected in pass 2)
  typename A::Force p;               // articulated bias force p^A
  typename A::Force U;               // I^A S
  double inverse_D = 0.0;            // 1 / (Sᵀ I^A S)
  double u = 0.0;                    // τ − Sᵀ p^A
};

template <class A, int kLinks>
using ArticulatedBodies = std::array<ArticulatedBody<A>, static_cast<std::size_t>(kLinks) + 1>;

// v̇ (nv) for q (nq), v (nv) and the joint torques (n) of a model whose
// constants are in `d` (update_kinematics is not needed: ABA makes its own
// transforms). kLinks > 0 fixes the number of links at compile time, so the
// loops unroll; kLinks = 0 takes `num_links` at run time. `body` has room for
// num_links + 1 bodies. Returns false, with NaN accelerations, when an
// articulated inertia is not positive definite (only for corrupted states).
template <class A, int kLinks, std::size_t kBodies>
bool articulated_body_forward_dynamics(const AlgorithmData<A>& d, int num_links,
                                       std::array<ArticulatedBody<A>, kBodies>& body,
                                       const double* q, const double* v, const double* tau,
                                       double* vdot) {
  static_assert(kLinks >= 0 && (kLinks == 0 || static_cast<std::size_t>(kLinks) < kBodies));
  using Force = typename A::Force;
  const int nb = d.base_dofs;  // a spatial algebra runs planar bases too
  const int n = kLinks > 0 ? kLinks : num_links;
  const double* q_joint = q + d.base_coords;
  const double* v_joint = v + nb;

  // Pass 1, base to tip: twists, velocity-product accelerations c_i = v_i × S_i q̇_i,
  // rigid-body inertias and bias forces p_i = v_i ×* I_i v_i.
  const typename A::BaseFrame base = A::base_frame(d.planar_base, q);
  ArticulatedBody<A>& root = body[0];
  root.v = A::base_twist(base, v);
  root.I = A::articulated(d.inertia[0]);
  root.p = A::cross_force(root.v, A::multiply(d.inertia[0], root.v));
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ArticulatedBody<A>& b = body[k];
    b.X = A::joint_transform(d.joint[k], q_joint[i - 1]);
    b.v = A::apply(b.X, body[k - 1].v);
    A::add_subspace(d.joint[k], v_joint[i - 1], b.v);
    b.c = A::cross_subspace(b.v, d.joint[k], v_joint[i - 1]);
    b.I = A::articulated(d.inertia[k]);
    b.p = A::cross_force(b.v, A::multiply(d.inertia[k], b.v));
  }

  // Pass 2, tip to base: each body's articulated inertia and bias force, with
  // its joint's freedom projected out, are passed on to the parent.
  bool ok = true;
  for (int i = n; i >= 1; --i) {
    const auto k = static_cast<std::size_t>(i);
    ArticulatedBody<A>& b = body[k];
    b.U = A::times_subspace(b.I, d.joint[k]);
    const double D = A::subspace_dot(d.joint[k], b.U);
    ok &= D > 0.0;
    b.inverse_D = 1.0 / D;
    b.u = tau[i - 1] - A::subspace_dot(d.joint[k], b.p);
    const Force w = b.U * b.inverse_D;
    A::subtract_outer(b.I, w, b.U);  // in place: pass 3 needs only U, D and u
    const Force pa = b.p + A::multiply(b.I, b.c) + w * b.u;
    A::add_to_parent(b.X, b.I, body[k - 1].I);
    body[k - 1].p += A::apply_transpose(b.X, pa);
  }

  // The base: I^A_0 a_0 + p^A_0 = 0, and v̇_B from a_0.
  ok = A::solve_base(base, root.I, root.p, root.v, root.a, vdot) && ok;

  // Pass 3, base to tip: accelerations and q̈_i = (u_i − U_iᵀ a_i) / D_i.
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ArticulatedBody<A>& b = body[k];
    b.a = A::apply(b.X, body[k - 1].a) + b.c;
    const double qdd = (b.u - A::dot(b.a, b.U)) * b.inverse_D;
    vdot[nb + i - 1] = qdd;
    A::add_subspace(d.joint[k], qdd, b.a);
  }

  if (!ok) {
    for (int i = 0; i < nb + n; ++i) vdot[i] = std::numeric_limits<double>::quiet_NaN();
  }
  return ok;
}

}  // namespace floatarm::core::detail
