#include "floatarm/core/dynamics.hpp"

#include <limits>
#include <string>

#include "dynamics_internal.hpp"
#include "floatarm/core/spec_error.hpp"
#include "small_cholesky.hpp"
#include "workspace_data.hpp"

namespace floatarm::core {

Workspace::Workspace(const RobotModel& model)
    : mass_matrix(MatX::Zero(model.nv(), model.nv())),
      bias(VecX::Zero(model.nv())),
      generalized_force(VecX::Zero(model.nv())),
      acceleration(VecX::Zero(model.nv())),
      rhs(VecX::Zero(model.nv())),
      factor(MatX::Zero(model.nv(), model.nv())),
      data_(std::make_unique<detail::WorkspaceData>(model)) {}

Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

namespace {

using detail::size_error;

// Sizes are checked once at each entry, never in the recursions (Pinocchio's habit).
inline void check_sizes(const RobotModel& model, const Workspace& ws,
                        const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>* v) {
  if (ws.nv() != model.nv()) throw SpecError("workspace", "was made for another model");
  if (q.size() != model.nq()) size_error("q", model.nq(), q.size());
  if (v != nullptr && v->size() != model.nv()) size_error("v", model.nv(), v->size());
}

bool use_planar(const RobotModel& model, Algebra algebra) {
  return model.planar() && algebra == Algebra::Automatic;
}

// Runs `body` with the algorithm data of the chosen algebra.
template <class Body>
void with_algebra(const RobotModel& model, Workspace& ws, Algebra algebra, Body&& body) {
  if (use_planar(model, algebra)) {
    body(ws.data().planar);
  } else {
    body(ws.data().spatial);
  }
}

}  // namespace

const MatX& mass_matrix(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                        Algebra algebra) {
  check_sizes(model, ws, q, nullptr);
  with_algebra(model, ws, algebra, [&](auto& d) {
    detail::update_kinematics(model, d, q);
    detail::mass_matrix(model, d, ws.mass_matrix);
  });
  return ws.mass_matrix;
}

const VecX& bias_forces(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                        const Eigen::Ref<const VecX>& v, Algebra algebra) {
  check_sizes(model, ws, q, &v);
  with_algebra(model, ws, algebra, [&](auto& d) {
    detail::update_kinematics(model, d, q);
    detail::inverse_dynamics(model, d, v, nullptr, ws.bias);
  });
  return ws.bias;
}

const VecX& inverse_dynamics(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& vdot,
                             Algebra algebra) {
  check_sizes(model, ws, q, &v);
  if (vdot.size() != model.nv()) throw SpecError("vdot", "wrong size");
  const VecX& acceleration = ws.rhs = vdot;
  with_algebra(model, ws, algebra, [&](auto& d) {
    detail::update_kinematics(model, d, q);
    detail::inverse_dynamics(model, d, v, &acceleration, ws.generalized_force);
  });
  return ws.generalized_force;
}

namespace {

// The ABA kernel of the workspace for `algebra` (chosen when it was made).
bool articulated_body(const RobotModel& model, Workspace& ws, Algebra algebra, const double* q,
                      const double* v, const double* tau, double* vdot) {
  detail::WorkspaceData& data = ws.data();
  const detail::ArticulatedBodyKernel kernel =
      use_planar(model, algebra) ? data.automatic_kernel : data.spatial_kernel;
  return kernel(data, q, v, tau, vdot);
}

// v̇ = M⁻¹ (τ − N) by CRBA, RNEA and a Cholesky factorisation (the method before ABA).
void composite_rigid_body(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                          const Eigen::Ref<const VecX>& v,
                          const Eigen::Ref<const VecX>& joint_torque, Algebra algebra) {
  with_algebra(model, ws, algebra, [&](auto& d) {
    detail::update_kinematics(model, d, q);
    detail::inverse_dynamics(model, d, v, nullptr, ws.bias);
    detail::mass_matrix(model, d, ws.mass_matrix);
  });
  const int nb = model.base_dofs();
  ws.rhs.head(nb) = -ws.bias.head(nb);  // eq 14 with τ = 0 on the base
  ws.rhs.tail(model.num_links()) = joint_torque - ws.bias.tail(model.num_links());
  // M is consumed by the factorisation: factor a copy so ws.mass_matrix stays M(q).
  ws.factor = ws.mass_matrix;
  ws.acceleration = ws.rhs;
  if (!detail::cholesky_solve_in_place(ws.factor, ws.acceleration)) {
    ws.acceleration.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

inline void check_torque_size(const RobotModel& model, const Eigen::Ref<const VecX>& joint_torque) {
  if (joint_torque.size() != model.num_links()) {
    size_error("joint_torque", model.num_links(), joint_torque.size());
  }
}

}  // namespace

namespace detail {

void size_error(const char* what, int expected, Eigen::Index got) {
  const std::string unit =
      what[0] == 'q' ? " coordinates" : (what[0] == 'v' ? " velocities" : " values");
  throw SpecError(what,
                  "expected " + std::to_string(expected) + unit + ", got " + std::to_string(got));
}

const VecX& forward_dynamics(const RobotModel& model, Workspace& ws,
                             const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra,
                             ForwardDynamicsMethod method) {
  check_sizes(model, ws, q, &v);
  check_torque_size(model, joint_torque);
  if (method == ForwardDynamicsMethod::CompositeRigidBody) {
    composite_rigid_body(model, ws, q, v, joint_torque, algebra);
  } else {
    articulated_body(model, ws, algebra, q.data(), v.data(), joint_torque.data(),
                     ws.acceleration.data());
  }
  return ws.acceleration;
}

bool forward_dynamics_unchecked(Workspace& ws, const double* q, const double* v,
                                const double* joint_torque, double* vdot) {
  WorkspaceData& data = ws.data();
  return data.automatic_kernel(data, q, v, joint_torque, vdot);
}

}  // namespace detail

// ABA: Featherstone (2008), ch. 7 and 9.3 (articulated_body_planar.hpp,
// articulated_body.hpp), by the kernel the workspace picked for the model
// (articulated_body_kernels.cpp). M and N are not formed (ws.mass_matrix and
// ws.bias keep what they held). A failure leaves NaN in v̇ (see dynamics.hpp).
const VecX& forward_dynamics(const RobotModel& model, Workspace& ws,
                             const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra) {
  check_sizes(model, ws, q, &v);
  check_torque_size(model, joint_torque);
  articulated_body(model, ws, algebra, q.data(), v.data(), joint_torque.data(),
                   ws.acceleration.data());
  return ws.acceleration;
}

double kinetic_energy(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& v) {
  check_sizes(model, ws, q, &v);
  // K = Σ ½ v_iᵀ I_i v_i over the bodies (paper eqs 4–8); equals ½ vᵀ M v.
  auto& d = ws.data().spatial;
  detail::update_kinematics(model, d, q);
  detail::update_velocities(model, d, v);
  double energy = 0.0;
  const auto bodies = static_cast<std::size_t>(model.num_links() + 1);
  for (std::size_t k = 0; k < bodies; ++k) {
    energy += 0.5 * d.v[k].dot(detail::SpatialAlgebra::multiply(d.inertia[k], d.v[k]));
  }
  return energy;
}

Momentum momentum(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                  const Eigen::Ref<const VecX>& v) {
  check_sizes(model, ws, q, &v);
  auto& d = ws.data().spatial;
  detail::update_kinematics(model, d, q);
  detail::update_velocities(model, d, v);
  Momentum total;
  Pose world = base_pose(model, q);
  const auto bodies = static_cast<std::size_t>(model.num_links() + 1);
  for (std::size_t k = 0; k < bodies; ++k) {
    if (k > 0) {  // world pose of body k from its parent's: R_k = R_p Eᵀ, p_k = p_p + R_p r
      world.position += world.rotation * d.X[k].r;
      world.rotation = world.rotation * d.X[k].E.transpose();
    }
    // Body momentum about its frame origin, body coordinates: (angular, linear) = I v.
    const detail::SpatialAlgebra::Force h = detail::SpatialAlgebra::multiply(d.inertia[k], d.v[k]);
    const Vec3 linear = world.rotation * h.tail<3>();
    total.linear += linear;
    total.angular += world.rotation * h.head<3>() + world.position.cross(linear);
  }
  return total;
}

}  // namespace floatarm::core
