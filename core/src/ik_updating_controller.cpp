#include "ik_updating_controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "endpoint_correction.hpp"
#include "floatarm/core/inverse_kinematics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/simulated_time.hpp"
#include "floatarm/core/time_scaling.hpp"

namespace floatarm::core::detail {
namespace {

VecX joint_torque_limits(const RobotModel& model) {
  VecX limits(model.num_links());
  for (int i = 0; i < model.num_links(); ++i) limits(i) = model.link(i).limits.torque_max;
  return limits;
}

// PD(ID) gains from the error dynamics (eqs 33–36), scaled by each joint's nominal inertia.
ServoGains servo_gains(const ScenarioSpec& spec, const RobotModel& model) {
  return gains_from_natural_frequency(
      spec.controller.omega_n, spec.controller.zeta,
      Eigen::Map<const VecX>(model.nominal_joint_inertia().data(), model.num_links()),
      spec.controller.ki_per_unit);
}

}  // namespace

IkUpdatingController::IkUpdatingController(const ScenarioSpec& spec, const RobotModel& model)
    : spec_(spec),
      model_(model),
      dt_(spec.control_period_s),
      heuristic_mass_ratio_(spec.mass_ratio_estimate > 0.0 ? spec.mass_ratio_estimate
                                                           : model.mass_ratio()),
      servo_(servo_gains(spec, model), joint_torque_limits(model), spec.controller.update_offset),
      servo_state_(servo_.make_state()),
      goal_(VecX::Zero(model.num_links())),
      q_desired_(VecX::Zero(model.num_links())),
      qd_desired_(VecX::Zero(model.num_links())),
      qdd_desired_(VecX::Zero(model.num_links())) {}

std::optional<Stop> IkUpdatingController::begin_movement(const MovementRequest& request,
                                                         const VecX& q, const VecX& v,
                                                         MovementPlan& plan) {
  const int n = model_.num_links();
  if (std::optional<Stop> stop = solve(request.eoc_at_start, q, goal_)) return stop;
  const double duration = scaled_duration(request.nominal_duration_s, q, goal_);
  plan.periods = movement_periods(duration, dt_);  // whole control periods
  plan.duration_s = static_cast<double>(plan.periods) * dt_;
  duration_s_ = plan.duration_s;

  // Quintics from the measured joint state (q, q̇, 0) to the goal at rest (eqs 22–27).
  std::vector<QuinticSegment> segments;
  for (int i = 0; i < n; ++i) {
    segments.emplace_back(0.0,
                          QuinticState{q(model_.base_coords() + i), v(model_.base_dofs() + i), 0.0},
                          duration_s_, QuinticState{goal_(i), 0.0, 0.0});
  }
  trajectory_ = JointTrajectory(std::move(segments));

  // Update instants → the first control tick at or after each (ticks 0 and ≥ end excluded:
  // tick 0 is the initial solve, the end has no motion left to correct).
  update_ticks_.clear();
  next_update_ = 0;
  for (double percent :
       update_times_percent(*request.schedule, heuristic_mass_ratio_, request.delta_e_percent)) {
    const long tick = static_cast<long>(std::ceil(percent / 100.0 * duration_s_ / dt_ - 1e-9));
    if (tick > 0 && tick < plan.periods &&
        (update_ticks_.empty() || update_ticks_.back() != tick)) {
      update_ticks_.push_back(tick);
    }
  }
  eoc_at_updates_ = request.eoc_at_updates;
  servo_.reset(servo_state_);
  return std::nullopt;
}

std::optional<Stop> IkUpdatingController::control(long tick, const VecX& q, const VecX& v,
                                                  VecX& torque, bool& updated) {
  const int n = model_.num_links();
  const double t = static_cast<double>(tick) * dt_;
  const auto joints = q.tail(n);
  const auto joint_rates = v.tail(n);
  if (next_update_ < update_ticks_.size() && update_ticks_[next_update_] == tick) {
    ++next_update_;
    if (std::optional<Stop> stop = solve(eoc_at_updates_, q, goal_)) return stop;
    if (servo_.offset_mode() == UpdateOffsetMode::LastTorque) {
      trajectory_.evaluate_unchecked(t, q_desired_, qd_desired_, qdd_desired_);
      // docs/paper-reading.md §5: start from the measured q, q̇ and the previous desired q̈.
      trajectory_.replan_at(t, joints, joint_rates, qdd_desired_, goal_);
      servo_.on_trajectory_update(servo_state_);  // τ_update (§6)
    } else {
      trajectory_.replan_from_desired_at(t, goal_);
    }
    updated = true;
  }
  trajectory_.evaluate_unchecked(t, q_desired_, qd_desired_, qdd_desired_);
  servo_.step_unchecked(servo_state_, q_desired_, qd_desired_, joints, joint_rates, dt_,
                        torque);  // eq 32
  return std::nullopt;
}

void IkUpdatingController::end_movement() {
  trajectory_.evaluate_unchecked(duration_s_, q_desired_, qd_desired_, qdd_desired_);
}

Vec3 IkUpdatingController::ik_target(bool overcompensate, const VecX& q) const {
  if (!overcompensate) return spec_.target_m;
  return overcompensated_target(spec_.target_m, end_effector_position(model_, q), spec_.eoc.gain);
}

// Solves the IK with the base held where it is now (§4). An overcompensated target beyond
// the workspace falls back to the desired point itself: EOC is a refinement and must not
// end a movement that the plain target allows.
std::optional<Stop> IkUpdatingController::solve(bool overcompensate, const VecX& q,
                                                VecX& solution) const {
  const Pose base = base_pose(model_, q);
  const VecX joints = q.tail(model_.num_links());
  IkResult ik =
      solve_inverse_kinematics(model_, base, ik_target(overcompensate, q), joints, spec_.ik);
  if (!ik.solved() && overcompensate) {
    ik = solve_inverse_kinematics(model_, base, spec_.target_m, joints, spec_.ik);
  }
  if (ik.solved()) {
    solution = ik.joint_positions;
    return std::nullopt;
  }
  if (ik.status == IkStatus::JointLimit) return Stop{Termination::JointLimit, ik.message};
  return Stop{Termination::Unreachable, "the target is outside the workspace: " + ik.message};
}

// The movement time after velocity time scaling (§5) of the move from q to `goal`.
double IkUpdatingController::scaled_duration(double nominal_s, const VecX& q,
                                             const VecX& goal) const {
  const int n = model_.num_links();
  VecX max_speed(n);
  for (int i = 0; i < n; ++i) {
    max_speed(i) =
        std::min(spec_.trajectory.max_joint_velocity, model_.link(i).limits.velocity_max);
  }
  const bool limited =
      (max_speed.array() < kInfinity).any() || std::isfinite(spec_.trajectory.max_movement_time_s);
  if (!limited) return nominal_s;
  const VecX delta = goal - q.tail(n);
  return scale_rest_to_rest(delta, nominal_s, max_speed, spec_.trajectory.max_movement_time_s)
      .duration_s;
}

}  // namespace floatarm::core::detail
