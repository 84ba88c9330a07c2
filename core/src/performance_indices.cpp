#include "performance_indices.hpp"

#include <algorithm>

#include "floatarm/core/kinematics.hpp"

namespace floatarm::core::detail {

double end_effector_error_m(const RobotModel& model, const VecX& q, const Vec3& target_m) {
  return (end_effector_position(model, q) - target_m).norm();
}

PerformanceIndices::PerformanceIndices(const RobotModel& model, const VecX& q_start)
    : model_(model),
      base_start_(base_pose(model, q_start)),
      joints_before_(VecX::Zero(model.num_links())),
      v_before_(VecX::Zero(model.nv())) {}

void PerformanceIndices::begin_period(const VecX& q, const VecX& v) {
  joints_before_ = q.tail(model_.num_links());
  v_before_ = v;
}

void PerformanceIndices::end_period(const VecX& q, const VecX& v, const VecX& torque, double dt_s,
                                    MovementResult& movement) {
  const int n = model_.num_links();
  // EN_j = ∫ Σ|τ_i q̇_i| dt with τ held over the period: Σ|τ_i||Δq_i|
  // (exact while no joint reverses within one period).
  movement.energy_J +=
      (torque.cwiseAbs().array() * (q.tail(n) - joints_before_).cwiseAbs().array()).sum();

  // DIST_b: base accelerations as velocity change over the period, displacement and
  // rotation from the start.
  const int linear = model_.planar() ? 2 : 3;
  const int angular_at = model_.planar() ? 2 : 3;
  const int angular = model_.planar() ? 1 : 3;
  base_.peak_linear_acceleration_m_s2 = std::max(
      base_.peak_linear_acceleration_m_s2, (v.head(linear) - v_before_.head(linear)).norm() / dt_s);
  base_.peak_angular_acceleration_rad_s2 = std::max(
      base_.peak_angular_acceleration_rad_s2,
      (v.segment(angular_at, angular) - v_before_.segment(angular_at, angular)).norm() / dt_s);
  base_.max_displacement_m = std::max(
      base_.max_displacement_m, (base_pose(model_, q).position - base_start_.position).norm());
  base_.max_rotation_rad = std::max(base_.max_rotation_rad, rotation_from_start(q));
}

void PerformanceIndices::finish(const VecX& q, const Vec3& target_m, ScenarioResult& result) const {
  result.final_error_m = end_effector_error_m(model_, q, target_m);
  result.base = base_;
  result.base.final_displacement_m = (base_pose(model_, q).position - base_start_.position).norm();
  result.base.final_rotation_rad = rotation_from_start(q);
  for (const MovementResult& m : result.movements) {
    result.energy_J += m.energy_J;
    result.num_updates += static_cast<int>(m.update_times_s.size());
  }
}

double PerformanceIndices::rotation_from_start(const VecX& q) const {
  const Mat3 relative = base_start_.rotation.transpose() * base_pose(model_, q).rotation;
  return Eigen::AngleAxisd(relative).angle();
}

}  // namespace floatarm::core::detail
