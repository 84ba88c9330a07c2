#pragma once
// The articulated-body algorithm of articulated_body.hpp written out in scalars
// for the planar algebra, where it is the hot path of every planar simulation
// (the paper's system: 3-DOF base, 2 revolute links). Same recursion, same
// conventions (planar_algebra.hpp: motion (ω, v_x, v_y), force (n, f_x, f_y),
// body coordinates); what the generic version cannot see is used here:
//   - articulated inertias are symmetric 3x3: six numbers;
//   - a revolute joint (S = (σ, 0, 0)) leaves I − U Uᵀ/D with a zero first row
//     and column, so only its 2x2 linear block is rotated and translated to the
//     parent (C' = Eᵀ C E by the double angle, then b = C' p, a = pᵀ C' p);
//   - velocity-product accelerations have no angular part;
//   - the base's 3x3 system is solved by its adjugate (one reciprocal).
// The tests check it against CRBA + RNEA + Cholesky in both algebras.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "planar_algebra.hpp"
#include "rigid_body_algorithms.hpp"
#include "sincos.hpp"

namespace floatarm::core::detail {

// Per-body scratch of one planar ABA call. Left uninitialised on purpose: every
// field is written before it is read, and zeroing it would cost a tenth of a call.
struct PlanarArticulatedBody {
  double cos_a, sin_a, rx, ry;          // parent → body transform
  double w, vx, vy;                     // twist
  double c1, c2;                        // velocity-product acceleration (0, c1, c2)
  double I00, I01, I02, I11, I12, I22;  // articulated inertia (symmetric)
  double p0, p1, p2;                    // articulated bias force
  double U0, U1, U2;                    // I S
  double K00, K01, K02, K11, K12, K22;  // I − U Uᵀ / D, what the parent feels
  double inverse_D, u;                  // 1 / Sᵀ I S, τ − Sᵀ p
  double a0, a1, a2;                    // acceleration
};

template <int kCapacity>
using PlanarArticulatedBodies =
    std::array<PlanarArticulatedBody, static_cast<std::size_t>(kCapacity) + 1>;

namespace planar_aba {

// The rigid-body inertia as the articulated body's starting inertia.
inline void start_inertia(const PlanarAlgebra::Inertia& inertia, PlanarArticulatedBody& b) {
  b.I00 = inertia.I;
  b.I01 = -inertia.h.y();
  b.I02 = inertia.h.x();
  b.I11 = inertia.m;
  b.I12 = 0.0;
  b.I22 = inertia.m;
}

// The rigid body's bias force p = v ×* (I v) (whose moment is v_lin × f_lin: the
// moment of I v drops out).
inline void start_bias(const PlanarAlgebra::Inertia& inertia, PlanarArticulatedBody& b) {
  const double m = inertia.m, hx = inertia.h.x(), hy = inertia.h.y();
  const double f1 = m * b.vx - b.w * hy;
  const double f2 = m * b.vy + b.w * hx;
  b.p0 = b.vx * f2 - b.vy * f1;
  b.p1 = -b.w * f2;
  b.p2 = b.w * f1;
}

// parent.I += Xᵀ K X for the body's projected inertia K (planar_algebra.hpp,
// PlanarAlgebra::to_parent for rigid inertias). kLinearOnly: K00 = K01 = K02 = 0.
template <bool kLinearOnly>
inline void add_to_parent(const PlanarArticulatedBody& b, PlanarArticulatedBody& parent) {
  const double k11 = b.K11, k12 = b.K12, k22 = b.K22;
  const double c = b.cos_a, s = b.sin_a;
  const double c2 = c * c - s * s, s2 = 2.0 * c * s;
  const double mean = 0.5 * (k11 + k22), half_difference = 0.5 * (k11 - k22);
  const double rotated_difference = c2 * half_difference - s2 * k12;
  const double C11 = mean + rotated_difference, C22 = mean - rotated_difference;
  const double C12 = s2 * half_difference + c2 * k12;
  // C' p with p = perp(r) = (−r_y, r_x), written without the negation.
  const double Cp0 = C12 * b.rx - C11 * b.ry, Cp1 = C22 * b.rx - C12 * b.ry;
  parent.I11 += C11;
  parent.I12 += C12;
  parent.I22 += C22;
  if constexpr (kLinearOnly) {
    parent.I01 += Cp0;
    parent.I02 += Cp1;
    parent.I00 += b.rx * Cp1 - b.ry * Cp0;
  } else {
    const double b0 = c * b.K01 - s * b.K02, b1 = s * b.K01 + c * b.K02;
    parent.I01 += b0 + Cp0;
    parent.I02 += b1 + Cp1;
    parent.I00 += b.K00 + 2.0 * (b1 * b.rx - b0 * b.ry) + (b.rx * Cp1 - b.ry * Cp0);
  }
}

}  // namespace planar_aba

// v̇ (nv = 3 + n) of a planar model whose constants are in `d`, for q (nq),
// v (nv) and joint torques (n). kLinks > 0 fixes n at compile time (the loops
// unroll), 0 takes `num_links`. `body` has room for n + 1 bodies. Returns
// false, with NaN accelerations, when an articulated inertia is not positive
// definite (only for corrupted states).
// The arrays must not overlap (__restrict: without it every store to `body`
// or `vdot` would force the model constants and inputs to be reloaded).
template <int kLinks, bool kAllRevolute = false>
bool planar_articulated_body_forward_dynamics(const AlgorithmData<PlanarAlgebra>& d, int num_links,
                                              PlanarArticulatedBody* __restrict body,
                                              const double* __restrict q,
                                              const double* __restrict v,
                                              const double* __restrict tau,
                                              double* __restrict vdot) {
  const int n = kLinks > 0 ? kLinks : num_links;
  const double* q_joint = q + 3;
  const double* v_joint = v + 3;

  // The transforms (sincos.hpp: inline, so the n + 1 evaluations interleave).
  const SinCos base_angle = sincos(q[2]);
  const double cos_b = base_angle.cos, sin_b = base_angle.sin;
  for (int i = 1; i <= n; ++i) {
    const PlanarAlgebra::Joint& j = d.joint[static_cast<std::size_t>(i)];
    PlanarArticulatedBody& b = body[i];
    const double qi = q_joint[i - 1];
    if (kAllRevolute || j.revolute) {
      // angle = quadrant·π/2 + r: cos(origin + angle) from the origin rotated by
      // the quadrant (a table) and r, the same products as with sincos().
      const ReducedSinCos angle = reduced_sincos(j.axis_z * qi);
      const auto k = static_cast<std::size_t>(angle.quadrant);
      b.cos_a = j.cos_ok[k] * angle.cos - j.sin_ok[k] * angle.sin;
      b.sin_a = j.sin_ok[k] * angle.cos + j.cos_ok[k] * angle.sin;
      b.rx = j.r_o.x();
      b.ry = j.r_o.y();
    } else {
      b.cos_a = j.cos_o;
      b.sin_a = j.sin_o;
      b.rx = j.r_o.x() + qi * j.slide.x();
      b.ry = j.r_o.y() + qi * j.slide.y();
    }
  }

  // Pass 2a, tip to base, the configuration-dependent half: articulated
  // inertias, each joint projected out (U, D, K) and K passed to the parent.
  // It needs no velocity, and its chain of divisions is the longest in the
  // kernel, so it goes first: the velocity pass then runs beside it.
  PlanarArticulatedBody& root = body[0];
  planar_aba::start_inertia(d.inertia[0], root);
  for (int i = 1; i <= n; ++i) {
    planar_aba::start_inertia(d.inertia[static_cast<std::size_t>(i)], body[i]);
  }
  bool ok = true;
  for (int i = n; i >= 1; --i) {
    const PlanarAlgebra::Joint& j = d.joint[static_cast<std::size_t>(i)];
    PlanarArticulatedBody& b = body[i];
    if (kAllRevolute || j.revolute) {
      const double sigma = j.axis_z;
      b.U0 = sigma * b.I00;
      b.U1 = sigma * b.I01;
      b.U2 = sigma * b.I02;
      const double D = sigma * b.U0;
      ok &= D > 0.0;
      b.inverse_D = 1.0 / D;
      // K = I − U Uᵀ/D keeps only its linear block.
      const double w1 = b.U1 * b.inverse_D, w2 = b.U2 * b.inverse_D;
      b.K00 = b.K01 = b.K02 = 0.0;
      b.K11 = b.I11 - w1 * b.U1;
      b.K12 = b.I12 - w1 * b.U2;
      b.K22 = b.I22 - w2 * b.U2;
      planar_aba::add_to_parent<true>(b, body[i - 1]);
    } else {
      const double sx = j.S(1), sy = j.S(2);
      b.U0 = b.I01 * sx + b.I02 * sy;
      b.U1 = b.I11 * sx + b.I12 * sy;
      b.U2 = b.I12 * sx + b.I22 * sy;
      const double D = sx * b.U1 + sy * b.U2;
      ok &= D > 0.0;
      b.inverse_D = 1.0 / D;
      const double w0 = b.U0 * b.inverse_D, w1 = b.U1 * b.inverse_D, w2 = b.U2 * b.inverse_D;
      b.K00 = b.I00 - w0 * b.U0;
      b.K01 = b.I01 - w0 * b.U1;
      b.K02 = b.I02 - w0 * b.U2;
      b.K11 = b.I11 - w1 * b.U1;
      b.K12 = b.I12 - w1 * b.U2;
      b.K22 = b.I22 - w2 * b.U2;
      planar_aba::add_to_parent<false>(b, body[i - 1]);
    }
  }

  // Pass 1, base to tip: twists, c_i = v_i × S_i q̇_i, p_i = v_i ×* I_i v_i.
  root.w = v[2];  // S_B v_B = (Φ̇, Rᵀ Ṙ)
  root.vx = cos_b * v[0] + sin_b * v[1];
  root.vy = cos_b * v[1] - sin_b * v[0];
  planar_aba::start_bias(d.inertia[0], root);
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const PlanarAlgebra::Joint& j = d.joint[k];
    PlanarArticulatedBody& b = body[i];
    const PlanarArticulatedBody& parent = body[i - 1];
    const double qdi = v_joint[i - 1];
    // X v_parent: the parent's twist at this origin, in these axes.
    const double ux = parent.vx - parent.w * b.ry, uy = parent.vy + parent.w * b.rx;
    b.w = parent.w;
    b.vx = b.cos_a * ux + b.sin_a * uy;
    b.vy = b.cos_a * uy - b.sin_a * ux;
    if (kAllRevolute || j.revolute) {
      const double joint_rate = j.axis_z * qdi;
      b.w += joint_rate;
      b.c1 = joint_rate * b.vy;
      b.c2 = -joint_rate * b.vx;
    } else {
      const double jx = j.S(1) * qdi, jy = j.S(2) * qdi;
      b.vx += jx;
      b.vy += jy;
      b.c1 = -b.w * jy;
      b.c2 = b.w * jx;
    }
    planar_aba::start_bias(d.inertia[k], b);
  }

  // Pass 2b, tip to base, the velocity-dependent half: bias forces
  // p^a = p + K c + U u / D passed to the parent, u = τ − Sᵀ p.
  for (int i = n; i >= 1; --i) {
    const PlanarAlgebra::Joint& j = d.joint[static_cast<std::size_t>(i)];
    PlanarArticulatedBody& b = body[i];
    PlanarArticulatedBody& parent = body[i - 1];
    double pa0;
    if (kAllRevolute || j.revolute) {
      b.u = tau[i - 1] - j.axis_z * b.p0;
      // The moment of p^a is exactly the joint torque about the axis:
      // p0 + σ I00 (τ − σ p0) / (σ² I00) = τ / σ = σ τ (σ = ±1).
      pa0 = j.axis_z * tau[i - 1];
    } else {
      b.u = tau[i - 1] - (j.S(1) * b.p1 + j.S(2) * b.p2);
      pa0 = b.p0 + (b.K01 * b.c1 + b.K02 * b.c2) + b.U0 * (b.u * b.inverse_D);
    }
    const double ui = b.u * b.inverse_D;
    const double pa1 = b.p1 + (b.K11 * b.c1 + b.K12 * b.c2) + b.U1 * ui;
    const double pa2 = b.p2 + (b.K12 * b.c1 + b.K22 * b.c2) + b.U2 * ui;
    // Xᵀ pa: the force in parent axes, its moment about the parent origin.
    const double fx = b.cos_a * pa1 - b.sin_a * pa2, fy = b.sin_a * pa1 + b.cos_a * pa2;
    parent.p0 += pa0 + (b.rx * fy - b.ry * fx);
    parent.p1 += fx;
    parent.p2 += fy;
  }

  // The base: I^A_0 a_0 = −p^A_0 by the symmetric adjugate, a_0 = −adj(I) p / det I:
  // one reciprocal instead of LDLᵀ's three divisions in a row, on the critical
  // path between pass 2 and pass 3. Positive definite iff the leading minors
  // I00, c22 and det are positive (Sylvester).
  {
    const double c00 = root.I11 * root.I22 - root.I12 * root.I12;
    const double c01 = root.I02 * root.I12 - root.I01 * root.I22;
    const double c02 = root.I01 * root.I12 - root.I02 * root.I11;
    const double c11 = root.I00 * root.I22 - root.I02 * root.I02;
    const double c12 = root.I01 * root.I02 - root.I00 * root.I12;
    const double c22 = root.I00 * root.I11 - root.I01 * root.I01;
    const double det = root.I00 * c00 + root.I01 * c01 + root.I02 * c02;
    ok &= (root.I00 > 0.0) & (c22 > 0.0) & (det > 0.0);
    const double minus_inverse_det = -1.0 / det;
    root.a0 = (c00 * root.p0 + c01 * root.p1 + c02 * root.p2) * minus_inverse_det;
    root.a1 = (c01 * root.p0 + c11 * root.p1 + c12 * root.p2) * minus_inverse_det;
    root.a2 = (c02 * root.p0 + c12 * root.p1 + c22 * root.p2) * minus_inverse_det;
    // v̇_B = S_B⁻¹ (a_0 − c_B): R̈ = R (a_lin + ω perp(v_lin)), Φ̈ = α.
    const double x = root.a1 - root.w * root.vy, y = root.a2 + root.w * root.vx;
    vdot[0] = cos_b * x - sin_b * y;
    vdot[1] = sin_b * x + cos_b * y;
    vdot[2] = root.a0;
  }

  // Pass 3, base to tip: a_i = X a_parent + c_i, q̈_i = (u_i − U_iᵀ a_i) / D_i.
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const PlanarAlgebra::Joint& j = d.joint[k];
    PlanarArticulatedBody& b = body[i];
    const PlanarArticulatedBody& parent = body[i - 1];
    const double ux = parent.a1 - parent.a0 * b.ry, uy = parent.a2 + parent.a0 * b.rx;
    b.a0 = parent.a0;
    b.a1 = b.cos_a * ux + b.sin_a * uy + b.c1;
    b.a2 = (b.cos_a * uy - b.sin_a * ux) + b.c2;
    const double qdd = (b.u - (b.U0 * b.a0 + b.U1 * b.a1 + b.U2 * b.a2)) * b.inverse_D;
    vdot[3 + i - 1] = qdd;
    if (kAllRevolute || j.revolute) {
      b.a0 += j.axis_z * qdd;
    } else {
      b.a1 += j.S(1) * qdd;
      b.a2 += j.S(2) * qdd;
    }
  }

  if (!ok) {
    for (int i = 0; i < 3 + n; ++i) vdot[i] = std::numeric_limits<double>::quiet_NaN();
  }
  return ok;
}

}  // namespace floatarm::core::detail
