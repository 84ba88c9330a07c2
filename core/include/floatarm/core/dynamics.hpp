#pragma once
// Free-floating dynamics M(q) v̇ + N(q, v) = τ (paper eqs 12–14) with τ = 0 on
// the base coordinates, plus the invariants the tests check: kinetic energy,
// total momentum. Free functions over (model, workspace, state), after
// Pinocchio; outputs live in the workspace and are returned by reference.
// Dimensions: q (nq), v and v̇ (nv), joint_torque (n links); see robot_model.hpp.
// Another size, or a workspace made for another model, throws SpecError naming
// the argument (`q: expected 5 coordinates, got 4`).

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/workspace.hpp"

namespace floatarm::core {

// Which rigid-body algebra computes the dynamics. Automatic uses the planar
// algebra for planar bases (faster) and the spatial one otherwise; Spatial
// forces the general 3-D algorithm (used to cross-check the planar path).
enum class Algebra { Automatic, Spatial };

// M(q), nv x nv, symmetric positive definite (CRBA).
const MatX& mass_matrix(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                        Algebra algebra = Algebra::Automatic);

// N(q, v): Coriolis and centripetal generalised forces, nv (RNEA with v̇ = 0).
const VecX& bias_forces(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                        const Eigen::Ref<const VecX>& v, Algebra algebra = Algebra::Automatic);

// τ = M v̇ + N, nv. The base rows are the external wrench v̇ would need; they
// are zero when v̇ is what free-floating forward dynamics gives.
const VecX& inverse_dynamics(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& vdot,
                             Algebra algebra = Algebra::Automatic);

// v̇ = M⁻¹ (τ − N) with τ = [0 (base), joint_torque], nv. A mass matrix that
// fails to factor (only possible for corrupted states) yields NaN accelerations,
// which the integrator reports as a numerical failure.
const VecX& forward_dynamics(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque,
                             Algebra algebra = Algebra::Automatic);

// ½ vᵀ M v, J.
double kinetic_energy(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& v);

struct Momentum {
  Vec3 linear = Vec3::Zero();   // kg·m/s, inertial frame
  Vec3 angular = Vec3::Zero();  // kg·m²/s about the inertial origin, inertial frame
};

// Total momentum of base and links; constant in free floating (no external force).
Momentum momentum(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                  const Eigen::Ref<const VecX>& v);

}  // namespace floatarm::core
