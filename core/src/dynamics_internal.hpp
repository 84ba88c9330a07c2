#pragma once
// Entry points of floatarm_core's dynamics below the public API (dynamics.hpp):
// the choice of forward-dynamics method, for the tests that compare the
// methods, and an unchecked forward dynamics for the integrator's inner loop.

#include "floatarm/core/dynamics.hpp"

namespace floatarm::core::detail {

enum class ForwardDynamicsMethod {
  ArticulatedBody,     // ABA, O(n) (articulated_body.hpp): what forward_dynamics() uses
  CompositeRigidBody,  // M(q) by CRBA, N(q, v) by RNEA, then Cholesky: v̇ = M⁻¹ (τ − N)
};

// forward_dynamics() with the method chosen; same checks, same result up to round-off.
const VecX& forward_dynamics(const RobotModel& model, Workspace& ws,
                             const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra,
                             ForwardDynamicsMethod method);

// ABA with the default algebra and no size checks: q (nq), v (nv), joint_torque
// (n) and vdot (nv) must be arrays of the model's sizes, and ws made for it.
// Returns false (vdot NaN) when an articulated inertia is not positive definite.
using ForwardDynamicsKernel = bool (*)(const RobotModel& model, Workspace& ws, const double* q,
                                       const double* v, const double* joint_torque, double* vdot);

// The kernel for `model` (its base type and, for planar bases, its number of
// links), chosen once so that a caller in a loop skips the dispatch.
ForwardDynamicsKernel forward_dynamics_kernel(const RobotModel& model);

}  // namespace floatarm::core::detail
