#include "floatarm/core/open_loop.hpp"

#include <cmath>

#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {

void validate_open_loop_spec(const RobotModel& model, const OpenLoopSpec& spec) {
  if (spec.q0.size() != 0) {
    if (spec.q0.size() != model.nq()) {
      throw SpecError("q0", "expected " + std::to_string(model.nq()) + " coordinates");
    }
    if (!spec.q0.allFinite()) throw SpecError("q0", "must be finite");
    if (!model.planar() && spec.q0.segment<4>(3).norm() < 1e-9) {
      throw SpecError("q0", "the base quaternion must not be zero");
    }
  }
  if (spec.v0.size() != 0) {
    if (spec.v0.size() != model.nv()) {
      throw SpecError("v0", "expected " + std::to_string(model.nv()) + " velocities");
    }
    if (!spec.v0.allFinite()) throw SpecError("v0", "must be finite");
  }
  if (!std::isfinite(spec.duration_s) || spec.duration_s <= 0.0) {
    throw SpecError("duration_s", "must be a finite number > 0");
  }
  if (!std::isfinite(spec.control_period_s) || spec.control_period_s <= 0.0) {
    throw SpecError("control_period_s", "must be a finite number > 0");
  }
  if (spec.duration_s / spec.control_period_s > 1e7) {
    throw SpecError("duration_s", "more than 1e7 control periods; lengthen control_period_s");
  }
  if (spec.sample_every < 1) throw SpecError("sample_every", "must be >= 1");
  try {
    validate_integrator_options(spec.integrator);
  } catch (const SpecError& e) {
    throw e.prefixed("integrator");
  }
  double previous_time = -kInfinity;
  for (std::size_t k = 0; k < spec.torque_profile.size(); ++k) {
    const TorqueKnot& knot = spec.torque_profile[k];
    const std::string field = "torque_profile[" + std::to_string(k) + "]";
    if (!std::isfinite(knot.time_s) || knot.time_s < 0.0) {
      throw SpecError(field + ".time_s", "must be a finite number >= 0");
    }
    if (knot.time_s <= previous_time) throw SpecError(field + ".time_s", "knots must be in increasing time");
    previous_time = knot.time_s;
    if (knot.torque.size() != model.num_links()) {
      throw SpecError(field + ".torque", "expected " + std::to_string(model.num_links()) + " values");
    }
    if (!knot.torque.allFinite()) throw SpecError(field + ".torque", "must be finite");
  }
}

OpenLoopResult simulate_open_loop(const RobotModel& model, const OpenLoopSpec& spec) {
  validate_open_loop_spec(model, spec);
  const int n = model.num_links();
  VecX q = spec.q0.size() ? spec.q0 : model.neutral_configuration();
  normalize_configuration(model, q);
  VecX v = spec.v0.size() ? spec.v0 : VecX::Zero(model.nv());
  Integrator integrator(model, spec.integrator);
  Workspace ws(model);
  OpenLoopResult result;

  const long periods = std::lround(std::ceil(spec.duration_s / spec.control_period_s - 1e-9));
  std::size_t next_knot = 0;
  VecX torque = VecX::Zero(n);
  double work = 0.0;
  auto record = [&](double t) {
    TrajectorySample s;
    s.time_s = t;
    s.q = q;
    s.v = v;
    s.torque = torque;
    s.end_effector_m = end_effector_position(model, q);
    s.center_of_mass_m = center_of_mass(model, q);
    s.momentum = momentum(model, ws, q, v);
    s.kinetic_energy_J = kinetic_energy(model, ws, q, v);
    s.joint_work_J = work;
    result.samples.push_back(std::move(s));
  };
  for (long k = 0; k <= periods; ++k) {
    const double t = std::min(static_cast<double>(k) * spec.control_period_s, spec.duration_s);
    while (next_knot < spec.torque_profile.size() && spec.torque_profile[next_knot].time_s <= t + 1e-12) {
      torque = spec.torque_profile[next_knot++].torque;
    }
    if (k % spec.sample_every == 0 || k == periods) record(t);
    if (k == periods) break;
    const double dt = std::min(spec.control_period_s, spec.duration_s - t);
    const VecX joints_before = q.tail(n);
    if (!integrator.step(q, v, torque, dt)) {
      result.status = SimulationStatus::NumericalFailure;
      result.message = "the integration produced a non-finite state at t = " + std::to_string(t) + " s";
      return result;
    }
    work += torque.dot(q.tail(n) - joints_before);  // τ constant over the period: ∫τ·q̇ dt = τ·Δq
  }
  return result;
}

}  // namespace floatarm::core
