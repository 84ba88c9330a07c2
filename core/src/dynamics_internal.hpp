#pragma once
// Entry points of floatarm_core's dynamics below the public API (dynamics.hpp):
// the choice of forward-dynamics method and kernel, for the tests that compare
// them, and an unchecked forward dynamics for the integrator's inner loop.

#include "floatarm/core/dynamics.hpp"

namespace floatarm::core::detail {

enum class ForwardDynamicsMethod {
  ArticulatedBody,     // ABA, O(n) (articulated_body*.hpp): what forward_dynamics() uses
  CompositeRigidBody,  // M(q) by CRBA, N(q, v) by RNEA, then Cholesky: v̇ = M⁻¹ (τ − N)
};

// Which instruction set the ABA kernel is compiled for (articulated_body_kernels.cpp).
// Avx: the same code with three-operand AVX instructions and no FMA, so results
// are bit-identical to Baseline (SSE2). Best: Avx when available.
enum class KernelIsa { Baseline, Avx, Best };

// Whether this build has AVX kernels and this CPU (and OS) can run them.
bool avx_kernels_available();

// forward_dynamics() with the method (and, for ABA, the kernel) chosen; same
// checks, same result up to round-off. An unavailable ISA falls back to Baseline.
const VecX& forward_dynamics(const RobotModel& model, Workspace& ws,
                             const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra,
                             ForwardDynamicsMethod method, KernelIsa isa = KernelIsa::Best);

// forward_dynamics() with Algebra::Automatic and no size checks: q (nq), v (nv),
// joint_torque (n) and vdot (nv) must be arrays of the sizes of the model `ws`
// was made for. Returns false (vdot NaN) when an articulated inertia is not
// positive definite.
bool forward_dynamics_unchecked(Workspace& ws, const double* q, const double* v,
                                const double* joint_torque, double* vdot);

}  // namespace floatarm::core::detail
