#include "floatarm/core/scenario.hpp"

#include <cmath>
#include <optional>

#include "floatarm/core/inverse_kinematics.hpp"
#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario_result.hpp"

namespace floatarm::core {
namespace {

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw SpecError(field, message);
}

void positive(double value, const std::string& field) {
  require(std::isfinite(value) && value > 0.0, field, "must be a finite number > 0");
}

void positive_or_infinite(double value, const std::string& field) {
  require(!std::isnan(value) && value > 0.0, field, "must be > 0 (or omitted for no limit)");
}

}  // namespace

VecX default_initial_configuration(const RobotModel& model) {
  if (closed_form_two_link_applies(model)) return paper_initial_configuration(model);
  return model.neutral_configuration();
}

void validate_scenario(const ScenarioSpec& spec) {
  std::optional<RobotModel> model;
  try {
    model.emplace(spec.model);
  } catch (const SpecError& e) {
    throw e.prefixed("model");
  }
  if (spec.q0.size() != 0) {
    require(spec.q0.size() == model->nq(), "initial_state.q",
            "expected " + std::to_string(model->nq()) + " coordinates");
    require(spec.q0.allFinite(), "initial_state.q", "must be finite");
    if (!model->planar()) {
      require(spec.q0.segment<4>(3).norm() > 1e-9, "initial_state.q", "the base quaternion must not be zero");
    }
  }
  if (spec.v0.size() != 0) {
    require(spec.v0.size() == model->nv(), "initial_state.v",
            "expected " + std::to_string(model->nv()) + " velocities");
    require(spec.v0.allFinite(), "initial_state.v", "must be finite");
  }
  require(spec.target_m.allFinite(), "target_m", "must be finite");
  if (model->planar()) require(spec.target_m.z() == 0.0, "target_m", "must have z = 0 for a planar base");
  positive(spec.movement_time_s, "movement_time_s");
  positive(spec.control_period_s, "control_period_s");
  require(spec.control_period_s <= spec.movement_time_s, "control_period_s", "must not exceed movement_time_s");
  require(spec.movement_time_s / spec.control_period_s <= 1e7, "control_period_s",
          "more than 1e7 control periods per movement");

  positive(spec.servoing.movement_time_s, "servoing.movement_time_s");
  require(spec.servoing.movement_time_s / spec.control_period_s <= 1e7, "servoing.movement_time_s",
          "more than 1e7 control periods per movement");
  require(std::isfinite(spec.servoing.tolerance_m) && spec.servoing.tolerance_m >= 0.0,
          "servoing.tolerance_m", "must be a finite number >= 0");
  require(spec.servoing.max_servos >= 0 && spec.servoing.max_servos <= 1000, "servoing.max_servos",
          "must be in [0, 1000]");
  if (spec.servoing.own_schedule) validate(spec.servoing.schedule, "servoing.schedule");

  positive(spec.controller.omega_n, "controller.omega_n");
  require(std::isfinite(spec.controller.zeta) && spec.controller.zeta >= 0.0, "controller.zeta",
          "must be a finite number >= 0");
  require(std::isfinite(spec.controller.ki_per_unit) && spec.controller.ki_per_unit >= 0.0,
          "controller.ki_per_unit", "must be a finite number >= 0");
  // Sampling: the discrete servo is only meaningful well below the control rate (eq 40's spirit).
  require(spec.controller.omega_n * spec.control_period_s < 1.0, "controller.omega_n",
          "must be < 1 / control_period_s for a stable discrete servo");

  positive_or_infinite(spec.trajectory.max_joint_velocity, "trajectory.max_joint_velocity");
  positive_or_infinite(spec.trajectory.max_movement_time_s, "trajectory.max_movement_time_s");

  validate(spec.schedule, "schedule");
  require(std::isfinite(spec.mass_ratio_estimate) && spec.mass_ratio_estimate >= 0.0,
          "mass_ratio_estimate", "must be a finite number >= 0 (0 = the model's own)");

  require(std::isfinite(spec.eoc.gain) && spec.eoc.gain > 0.0 && spec.eoc.gain <= 1.0, "eoc.gain",
          "must be in (0, 1]");
  require(std::isfinite(spec.eoc.threshold_fraction) && spec.eoc.threshold_fraction >= 0.0,
          "eoc.threshold_fraction", "must be a finite number >= 0");

  positive(spec.ik.position_tolerance_m, "ik.position_tolerance_m");
  require(spec.ik.max_iterations >= 1 && spec.ik.max_iterations <= 100000, "ik.max_iterations",
          "must be in [1, 100000]");
  positive(spec.ik.initial_damping, "ik.initial_damping");
  if (spec.ik.method == IkMethod::ClosedFormTwoLink) {
    require(closed_form_two_link_applies(*model), "ik.method",
            "closed_form needs a planar arm of two revolute links");
  }
  try {
    validate_integrator_options(spec.integrator);
  } catch (const SpecError& e) {
    throw e.prefixed("integrator");
  }
  positive(spec.record.sample_period_s, "record.sample_period_s");
  require(spec.record.max_samples != 1, "record.max_samples", "must be 0 (no cap) or >= 2");
}

std::string to_string(EocMode mode) {
  switch (mode) {
    case EocMode::Off: return "off";
    case EocMode::Always: return "always";
    case EocMode::PaperRule: return "paper_rule";
  }
  return "?";
}

std::string to_string(EocApplication application) {
  return application == EocApplication::EverySolve ? "every_solve" : "movement_start";
}

std::string to_string(Termination termination) {
  switch (termination) {
    case Termination::Reached: return "reached";
    case Termination::MaxServos: return "max_servos";
    case Termination::Unreachable: return "unreachable";
    case Termination::JointLimit: return "joint_limit";
    case Termination::NumericalFailure: return "numerical_failure";
    case Termination::Stopped: return "stopped";
  }
  return "?";
}

std::vector<double> ScenarioResult::errors_cm() const {
  std::vector<double> errors;
  for (const MovementResult& m : movements) {
    if (m.completed) errors.push_back(100.0 * m.error_m);
  }
  return errors;
}

}  // namespace floatarm::core
