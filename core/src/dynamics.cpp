#include "floatarm/core/dynamics.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "planar_algebra.hpp"
#include "small_cholesky.hpp"
#include "rigid_body_algorithms.hpp"
#include "spatial_algebra.hpp"

namespace floatarm::core {

namespace detail {
struct WorkspaceData {
  explicit WorkspaceData(const RobotModel& model) : spatial(model), planar(model) {}
  AlgorithmData<SpatialAlgebra> spatial;
  AlgorithmData<PlanarAlgebra> planar;
};
}  // namespace detail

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

// Sizes are checked once at each entry, never in the recursions (Pinocchio's habit).
void check_sizes(const RobotModel& model, const Workspace& ws, const Eigen::Ref<const VecX>& q,
                 const Eigen::Ref<const VecX>* v) {
  if (ws.nv() != model.nv()) throw std::invalid_argument("workspace was made for another model");
  if (q.size() != model.nq()) {
    throw std::invalid_argument("q: expected " + std::to_string(model.nq()) + " coordinates, got " +
                                std::to_string(q.size()));
  }
  if (v != nullptr && v->size() != model.nv()) {
    throw std::invalid_argument("v: expected " + std::to_string(model.nv()) + " velocities, got " +
                                std::to_string(v->size()));
  }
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
  if (vdot.size() != model.nv()) throw std::invalid_argument("vdot: wrong size");
  const VecX& acceleration = ws.rhs = vdot;
  with_algebra(model, ws, algebra, [&](auto& d) {
    detail::update_kinematics(model, d, q);
    detail::inverse_dynamics(model, d, v, &acceleration, ws.generalized_force);
  });
  return ws.generalized_force;
}

const VecX& forward_dynamics(const RobotModel& model, Workspace& ws, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v,
                             const Eigen::Ref<const VecX>& joint_torque, Algebra algebra) {
  check_sizes(model, ws, q, &v);
  if (joint_torque.size() != model.num_links()) {
    throw std::invalid_argument("joint_torque: expected " + std::to_string(model.num_links()) +
                                " values, got " + std::to_string(joint_torque.size()));
  }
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
  for (std::size_t k = 0; k < d.v.size(); ++k) {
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
  for (std::size_t k = 0; k < d.v.size(); ++k) {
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
