// The paper's method (scenario_runner.hpp) as an outline that calls its stages:
//   the movements and the overcompensation, §8.3, §10   endpoint_correction.hpp
//   the controller within a movement, §4–6              ik_updating_controller.hpp
//     (what any controller stage offers)                controller_stage.hpp
//   the performance indices, §9                         performance_indices.hpp
//   the check that the integration resolves the motion  center_of_mass_drift.hpp
//   the sampled trajectory, bounded while it is taken    trajectory_recorder.hpp
#include "floatarm/core/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "center_of_mass_drift.hpp"
#include "endpoint_correction.hpp"
#include "floatarm/core/integrator.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/simulated_time.hpp"
#include "ik_updating_controller.hpp"
#include "movement_stop.hpp"
#include "performance_indices.hpp"
#include "trajectory_recorder.hpp"

namespace floatarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::Stop;

class ScenarioRun {
 public:
  ScenarioRun(const ScenarioSpec& spec, const RunLimits& limits)
      : spec_(spec),
        limits_(limits),
        model_(spec.model),
        integrator_(model_, spec.integrator),
        controller_(spec, model_),
        servoing_(spec),
        eoc_(spec.eoc, model_.arm_length_m()),
        q_(initial_configuration(spec, model_)),
        v_(spec.v0.size() ? spec.v0 : VecX::Zero(model_.nv())),
        torque_(VecX::Zero(model_.num_links())),
        indices_(model_, q_),
        drift_(model_, q_, v_),
        recorder_(movement_periods(spec.record.sample_period_s, spec.control_period_s),
                  spec.record.max_samples) {}

  // The first movement, then endpoint servos until the tolerance (EPS), overcompensated as
  // the spec says (EOC): §8.3, §10.
  ScenarioResult run() {
    for (int index = 0; index < servoing_.num_movements(); ++index) {
      const std::optional<Stop> stop = run_movement(index);
      result_.termination_movement = index;
      if (stop) {
        result_.termination = stop->reason;
        result_.message = stop->message;
        return finish();
      }
      const double error = result_.movements.back().error_m;
      if (servoing_.within_tolerance(error)) {
        result_.termination = Termination::Reached;
        return finish();
      }
      eoc_.after_movement(index, error);
    }
    result_.termination = Termination::MaxServos;
    result_.message = servoing_.limit_message();
    return finish();
  }

 private:
  static VecX initial_configuration(const ScenarioSpec& spec, const RobotModel& model) {
    VecX q = spec.q0.size() ? spec.q0 : default_initial_configuration(model);
    normalize_configuration(model, q);
    return q;
  }

  ScenarioResult finish() {
    indices_.finish(q_, spec_.target_m, result_);  // ACC_e, EN_j, NUM_u, DIST_b (§9)
    if (spec_.record.trajectory) {
      result_.trajectory_samples_taken = recorder_.requested_samples(ticks_);
      result_.trajectory = recorder_.finish();
    }
    return std::move(result_);
  }

  // One movement: the controller plans it from the measured state; then, every control
  // period, its torque is held over the period (zero-order hold) while the dynamics are
  // integrated, the indices measured and the integration checked.
  std::optional<Stop> run_movement(int index) {
    MovementResult movement;
    movement.index = index;
    movement.start_time_s = time_s_;
    movement.eoc = eoc_.at_movement_start();
    const double start_error = detail::end_effector_error_m(model_, q_, spec_.target_m);
    // Δe: required end-effector travel, % of the arm length, 0–200 (eq 44).
    movement.delta_e_percent = std::min(200.0, 100.0 * start_error / model_.arm_length_m());

    const detail::MovementRequest request{index,
                                          servoing_.nominal_duration_s(index),
                                          &servoing_.schedule(index),
                                          movement.delta_e_percent,
                                          eoc_.at_movement_start(),
                                          eoc_.at_updates()};
    detail::MovementPlan plan;
    std::optional<Stop> stop = stop_requested();
    if (!stop) stop = controller_.begin_movement(request, q_, v_, plan);
    if (!stop) stop = beyond_budget(index, plan);
    if (stop) {
      movement.completed = false;
      movement.error_m = kNaN;
      result_.movements.push_back(movement);
      return stop;
    }
    movement.duration_s = plan.duration_s;

    const double dt = spec_.control_period_s;
    long k = 0;
    for (; k < plan.periods; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (limits_.stop != nullptr && (stop = stop_requested(time_s_ + t))) break;
      bool updated = false;
      if ((stop = controller_.control(k, q_, v_, torque_, updated))) break;
      if (updated) movement.update_times_s.push_back(time_s_ + t);  // NUM_u
      if (spec_.record.trajectory && recorder_.due(ticks_ + k)) {
        recorder_.add(sample(time_s_ + t, index, torque_), ticks_ + k);
      }
      indices_.begin_period(q_, v_);
      if (!integrator_.step(q_, v_, torque_, dt)) {
        stop = Stop{Termination::NumericalFailure,
                    "non-finite state at t = " + std::to_string(time_s_ + t) + " s"};
        break;
      }
      indices_.end_period(q_, v_, torque_, dt, movement);  // EN_j, DIST_b
      if ((k + 1) % detail::CenterOfMassDrift::kCheckEvery == 0 || k + 1 == plan.periods) {
        if ((stop = drift_.check(q_, time_s_ + t + dt))) break;
      }
    }
    ticks_ += k;
    time_s_ += plan.duration_s;
    result_.simulated_time_s = time_s_;
    if (spec_.record.trajectory) {
      controller_.end_movement();
      recorder_.set_last(sample(time_s_, index, VecX::Zero(model_.num_links())));
    }
    if (stop) {
      movement.completed = false;
      movement.error_m = kNaN;
    } else {
      movement.error_m = detail::end_effector_error_m(model_, q_, spec_.target_m);  // ACC_e
    }
    result_.movements.push_back(movement);
    return stop;
  }

  // A requested stop (RunLimits::stop), at scenario time `t_s`.
  std::optional<Stop> stop_requested(double t_s = -1.0) const {
    if (limits_.stop == nullptr || !limits_.stop->cancelled()) return std::nullopt;
    return Stop{Termination::Stopped,
                "stopped on request at t = " + std::to_string(t_s < 0.0 ? time_s_ : t_s) + " s"};
  }

  // A movement that would end past the simulated-time budget (RunLimits) is not run.
  std::optional<Stop> beyond_budget(int index, const detail::MovementPlan& plan) const {
    if (time_s_ + plan.duration_s <= limits_.max_simulated_time_s) return std::nullopt;
    return Stop{Termination::Stopped,
                "movement " + std::to_string(index + 1) + " of " + std::to_string(plan.duration_s) +
                    " s would end at t = " + std::to_string(time_s_ + plan.duration_s) +
                    " s, past the budget of " + std::to_string(limits_.max_simulated_time_s) +
                    " s of simulated time"};
  }

  ScenarioSample sample(double t, int movement, const VecX& torque) const {
    ScenarioSample s;
    s.time_s = t;
    s.q = q_;
    s.v = v_;
    s.joint_desired = controller_.q_desired();
    s.joint_velocity_desired = controller_.qd_desired();
    s.torque = torque;
    s.end_effector_m = end_effector_position(model_, q_);
    s.movement = movement;
    return s;
  }

  const ScenarioSpec& spec_;
  const RunLimits& limits_;
  RobotModel model_;
  Integrator integrator_;
  detail::IkUpdatingController controller_;  // the controller stage (controller_stage.hpp)
  detail::EndpointServoing servoing_;
  detail::EndpointOvercompensation eoc_;
  VecX q_, v_;   // (nq), (nv): the simulated state
  VecX torque_;  // (n) of the current control period
  detail::PerformanceIndices indices_;
  detail::CenterOfMassDrift drift_;
  detail::TrajectoryRecorder recorder_;
  long ticks_ = 0;  // control periods run, over all movements
  double time_s_ = 0.0;
  ScenarioResult result_;
};

}  // namespace

ScenarioResult run_scenario(const ScenarioSpec& spec, const RunLimits& limits) {
  validate_scenario(spec);
  return ScenarioRun(spec, limits).run();
}

}  // namespace floatarm::core
