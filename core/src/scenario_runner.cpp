#include "floatarm/core/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/quintic.hpp"

namespace floatarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// How one movement ended, when it did not simply run to its end.
struct Stop {
  Termination reason;
  std::string message;
};

class ScenarioRun {
 public:
  explicit ScenarioRun(const ScenarioSpec& spec)
      : spec_(spec),
        model_(spec.model),
        integrator_(model_, spec.integrator),
        servo_(gains_from_natural_frequency(spec.controller.omega_n, spec.controller.zeta,
                                            Eigen::Map<const VecX>(model_.nominal_joint_inertia().data(),
                                                                   model_.num_links()),
                                            spec.controller.ki_per_unit),
               joint_torque_limits(model_), spec.controller.update_offset),
        servo_state_(servo_.make_state()) {
    q_ = spec.q0.size() ? spec.q0 : default_initial_configuration(model_);
    normalize_configuration(model_, q_);
    v_ = spec.v0.size() ? spec.v0 : VecX::Zero(model_.nv());
    base_start_ = base_pose(model_, q_);
    Workspace ws(model_);
    com_start_ = center_of_mass(model_, q_);
    com_velocity_ = momentum(model_, ws, q_, v_).linear / model_.total_mass_kg();
    const double dt = spec.control_period_s;
    sample_every_ = std::max<long>(1, std::lround(spec.record.sample_period_s / dt));
    heuristic_mass_ratio_ = spec.mass_ratio_estimate > 0.0 ? spec.mass_ratio_estimate : model_.mass_ratio();
  }

  ScenarioResult run() {
    bool eoc = spec_.eoc.mode == EocMode::Always;
    for (int index = 0; index <= spec_.servoing.max_servos; ++index) {
      const bool servo = index > 0;
      const double duration = servo ? spec_.servoing.movement_time_s : spec_.movement_time_s;
      const UpdateSchedule& schedule =
          servo && spec_.servoing.own_schedule ? spec_.servoing.schedule : spec_.schedule;
      const std::optional<Stop> stop = run_movement(index, duration, schedule, eoc);
      result_.termination_movement = index;
      if (stop) {
        result_.termination = stop->reason;
        result_.message = stop->message;
        return finish();
      }
      const double error = result_.movements.back().error_m;
      if (error <= spec_.servoing.tolerance_m) {
        result_.termination = Termination::Reached;
        return finish();
      }
      // §10: EOC for the remaining movements when the first misses by > 25 % of the arm.
      if (index == 0 && spec_.eoc.mode == EocMode::PaperRule &&
          error > spec_.eoc.threshold_fraction * model_.arm_length_m()) {
        eoc = true;
      }
    }
    result_.termination = Termination::MaxServos;
    result_.message = "the error is above the tolerance after " +
                      std::to_string(spec_.servoing.max_servos) + " servos";
    return finish();
  }

 private:
  static VecX joint_torque_limits(const RobotModel& model) {
    VecX limits(model.num_links());
    for (int i = 0; i < model.num_links(); ++i) limits(i) = model.link(i).limits.torque_max;
    return limits;
  }

  ScenarioResult finish() {
    result_.final_error_m = (end_effector_position(model_, q_) - spec_.target_m).norm();
    result_.base.final_displacement_m = (base_pose(model_, q_).position - base_start_.position).norm();
    result_.base.final_rotation_rad = rotation_from_start();
    for (const MovementResult& m : result_.movements) {
      result_.energy_J += m.energy_J;
      result_.num_updates += static_cast<int>(m.update_times_s.size());
    }
    return std::move(result_);
  }

  double rotation_from_start() const {
    const Mat3 relative = base_start_.rotation.transpose() * base_pose(model_, q_).rotation;
    return Eigen::AngleAxisd(relative).angle();
  }

  // p_ik = p_d + g (p_d − p_ee)  (§8.3; docs/paper-reading.md §9)
  Vec3 ik_target(bool overcompensate) const {
    if (!overcompensate) return spec_.target_m;
    const Vec3 tip = end_effector_position(model_, q_);
    return spec_.target_m + spec_.eoc.gain * (spec_.target_m - tip);
  }

  // Solves the IK with the base held where it is now (§4). An overcompensated
  // target beyond the workspace falls back to the desired point itself: EOC is
  // a refinement and must not end a movement that the plain target allows.
  std::optional<Stop> solve(bool overcompensate, VecX& solution) {
    const Pose base = base_pose(model_, q_);
    const VecX joints = q_.tail(model_.num_links());
    IkResult ik = solve_inverse_kinematics(model_, base, ik_target(overcompensate), joints, spec_.ik);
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

  // The movement time after velocity time scaling (§5) of the move to `goal`.
  double scaled_duration(double nominal_s, const VecX& goal) const {
    const int n = model_.num_links();
    VecX max_speed(n);
    for (int i = 0; i < n; ++i) {
      max_speed(i) = std::min(spec_.trajectory.max_joint_velocity, model_.link(i).limits.velocity_max);
    }
    const bool limited = (max_speed.array() < kInfinity).any() ||
                         std::isfinite(spec_.trajectory.max_movement_time_s);
    if (!limited) return nominal_s;
    const VecX delta = goal - q_.tail(n);
    return scale_rest_to_rest(delta, nominal_s, max_speed, spec_.trajectory.max_movement_time_s).duration_s;
  }

  void record_sample(double t, int movement, const VecX& q_desired, const VecX& qd_desired,
                     const VecX& torque) {
    ScenarioSample s;
    s.time_s = t;
    s.q = q_;
    s.v = v_;
    s.joint_desired = q_desired;
    s.joint_velocity_desired = qd_desired;
    s.torque = torque;
    s.end_effector_m = end_effector_position(model_, q_);
    s.movement = movement;
    result_.trajectory.push_back(std::move(s));
  }

  void track_base(const VecX& v_before, double dt) {
    const int linear = model_.planar() ? 2 : 3;
    const int angular_at = model_.planar() ? 2 : 3;
    const int angular = model_.planar() ? 1 : 3;
    BaseDisturbance& b = result_.base;
    b.peak_linear_acceleration_m_s2 = std::max(
        b.peak_linear_acceleration_m_s2, (v_.head(linear) - v_before.head(linear)).norm() / dt);
    b.peak_angular_acceleration_rad_s2 =
        std::max(b.peak_angular_acceleration_rad_s2,
                 (v_.segment(angular_at, angular) - v_before.segment(angular_at, angular)).norm() / dt);
    b.max_displacement_m = std::max(b.max_displacement_m, (base_pose(model_, q_).position - base_start_.position).norm());
    b.max_rotation_rad = std::max(b.max_rotation_rad, rotation_from_start());
  }

  std::optional<Stop> run_movement(int index, double nominal_duration_s, const UpdateSchedule& schedule,
                                   bool eoc) {
    const int n = model_.num_links();
    const double dt = spec_.control_period_s;
    MovementResult movement;
    movement.index = index;
    movement.start_time_s = time_s_;
    movement.eoc = eoc;
    const double start_error = (end_effector_position(model_, q_) - spec_.target_m).norm();
    // Δe: required end-effector travel, % of the arm length, 0–200 (eq 44).
    movement.delta_e_percent = std::min(200.0, 100.0 * start_error / model_.arm_length_m());

    VecX goal;
    if (std::optional<Stop> stop = solve(eoc, goal)) {
      movement.completed = false;
      movement.error_m = kNaN;
      result_.movements.push_back(movement);
      return stop;
    }
    const double duration = scaled_duration(nominal_duration_s, goal);
    const long periods = std::max<long>(1, std::lround(duration / dt));  // whole control periods
    const double movement_time = static_cast<double>(periods) * dt;
    movement.duration_s = movement_time;

    // Quintics from the measured joint state (q, q̇, 0) to the goal at rest (eqs 22–27).
    std::vector<QuinticSegment> segments;
    for (int i = 0; i < n; ++i) {
      segments.emplace_back(0.0, QuinticState{q_(model_.base_coords() + i), v_(model_.base_dofs() + i), 0.0},
                            movement_time, QuinticState{goal(i), 0.0, 0.0});
    }
    JointTrajectory trajectory(std::move(segments));

    // Update instants → the first control tick at or after each (ticks 0 and ≥ end excluded:
    // tick 0 is the initial solve, the end has no motion left to correct).
    std::vector<long> update_ticks;
    for (double percent : update_times_percent(schedule, heuristic_mass_ratio_, movement.delta_e_percent)) {
      const long tick = static_cast<long>(std::ceil(percent / 100.0 * movement_time / dt - 1e-9));
      if (tick > 0 && tick < periods && (update_ticks.empty() || update_ticks.back() != tick)) {
        update_ticks.push_back(tick);
      }
    }

    servo_.reset(servo_state_);
    VecX q_desired(n), qd_desired(n), qdd_desired(n), torque(n), joints(n), joint_rates(n);
    std::size_t next_update = 0;
    std::optional<Stop> stop;
    for (long k = 0; k < periods; ++k) {
      const double t = static_cast<double>(k) * dt;
      joints = q_.tail(n);
      joint_rates = v_.tail(n);
      if (next_update < update_ticks.size() && update_ticks[next_update] == k) {
        ++next_update;
        VecX new_goal;
        if ((stop = solve(eoc && spec_.eoc.apply_at == EocApplication::EverySolve, new_goal))) break;
        if (servo_.offset_mode() == UpdateOffsetMode::LastTorque) {
          trajectory.evaluate(t, q_desired, qd_desired, qdd_desired);
          // docs/paper-reading.md §5: start from the measured q, q̇ and the previous desired q̈.
          trajectory.replan_at(t, joints, joint_rates, qdd_desired, new_goal);
          servo_.on_trajectory_update(servo_state_);  // τ_update (§6)
        } else {
          trajectory.replan_from_desired_at(t, new_goal);
        }
        movement.update_times_s.push_back(time_s_ + t);
      }
      trajectory.evaluate(t, q_desired, qd_desired, qdd_desired);
      servo_.step(servo_state_, q_desired, qd_desired, joints, joint_rates, dt, torque);  // eq 32
      if (spec_.record.trajectory && (k % sample_every_ == 0)) {
        record_sample(time_s_ + t, index, q_desired, qd_desired, torque);
      }
      const VecX v_before = v_;
      if (!integrator_.step(q_, v_, torque, dt)) {
        stop = Stop{Termination::NumericalFailure,
                    "non-finite state at t = " + std::to_string(time_s_ + t) + " s"};
        break;
      }
      // EN_j = ∫ Σ|τ_i q̇_i| dt with τ held over the period: Σ|τ_i||Δq_i|
      // (exact while no joint reverses within one control period, 5 ms by default).
      movement.energy_J += (torque.cwiseAbs().array() * (q_.tail(n) - joints).cwiseAbs().array()).sum();
      track_base(v_before, dt);
      if ((k + 1) % kIntegrityCheckEvery == 0 || k + 1 == periods) {
        if ((stop = check_integration(time_s_ + t + dt))) break;
      }
    }
    const double elapsed = movement_time;
    time_s_ += elapsed;
    result_.simulated_time_s = time_s_;
    if (spec_.record.trajectory) {
      trajectory.evaluate(movement_time, q_desired, qd_desired, qdd_desired);
      record_sample(time_s_, index, q_desired, qd_desired, VecX::Zero(n));
    }
    if (stop) {
      movement.completed = false;
      movement.error_m = kNaN;
    } else {
      movement.error_m = (end_effector_position(model_, q_) - spec_.target_m).norm();  // ACC_e
    }
    result_.movements.push_back(movement);
    return stop;
  }

  // The system centre of mass moves at the initial momentum over the total mass
  // (no external force). A drift beyond 1e-4 of the arm length (0.4 mm for the
  // paper's arm; the default step keeps it near 1e-7) means the integration no
  // longer resolves the motion, typically a servo too stiff for the control rate:
  // report it instead of returning physics that did not happen.
  std::optional<Stop> check_integration(double t) const {
    const Vec3 expected = com_start_ + com_velocity_ * t;
    const double drift = (center_of_mass(model_, q_) - expected).norm();
    if (drift <= 1e-4 * model_.arm_length_m()) return std::nullopt;
    return Stop{Termination::NumericalFailure,
                "the system centre of mass drifted " + std::to_string(drift) + " m by t = " +
                    std::to_string(t) +
                    " s: the integration does not resolve the motion (servo too stiff for the "
                    "control period, or step too large)"};
  }

  static constexpr long kIntegrityCheckEvery = 10;

  const ScenarioSpec& spec_;
  RobotModel model_;
  Integrator integrator_;
  JointServo servo_;
  JointServoState servo_state_;
  VecX q_, v_;
  Pose base_start_;
  Vec3 com_start_ = Vec3::Zero();
  Vec3 com_velocity_ = Vec3::Zero();
  long sample_every_ = 10;
  double heuristic_mass_ratio_ = 1.0;
  double time_s_ = 0.0;
  ScenarioResult result_;
};

}  // namespace

ScenarioResult run_scenario(const ScenarioSpec& spec) {
  validate_scenario(spec);
  return ScenarioRun(spec).run();
}

}  // namespace floatarm::core
