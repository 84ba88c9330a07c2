#pragma once
// Entry points of floatarm_core's dynamics below the public API (dynamics.hpp):
// the choice of forward-dynamics method, for the tests that compare them, an unchecked forward
// dynamics for the integrator's inner loop, and the size error both report.

#include "floatarm/core/dynamics.hpp"

namespace floatarm::core::detail {

// Throws SpecError naming the argument: "q: expected 5 coordinates, got 4" (q... are
// coordinates, v... velocities, anything else values).
[[noreturn]] void size_error(const char* what, int expected, Eigen::Index got);

enum class ForwardDynamicsMethod {
  ArticulatedBody,     // ABA, O(n) (articulated_body*.hpp): what forward_dynamics() uses
  CompositeRigidBody,  // M(q) by CRBA, N(q, v) by RNEA, then Cholesky: v̇ = M⁻¹ (τ − N)
};

// forward_dynamics() with the method chosen; same checks, same result up to round-off.
const VecX& forward_dynamics(const RobotModel& model, Workspace& ws,
                             const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra,
                             ForwardDynamicsMethod method);

// forward_dynamics() with Algebra::Automatic and no size checks: q (nq), v (nv),
// joint_torque (n) and vdot (nv) must be arrays of the sizes of the model `ws`
// was made for. Returns false (vdot NaN) when an articulated inertia is not
// positive definite.
bool forward_dynamics_unchecked(Workspace& ws, const double* q, const double* v,
                                const double* joint_torque, double* vdot);

}  // namespace floatarm::core::detail
