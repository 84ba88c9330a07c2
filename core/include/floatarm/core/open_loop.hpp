#pragma once
// Open-loop simulation: a joint-torque profile applied to the free-floating
// system from a given state, sampled for inspection (`floatarm simulate`) and
// for the invariant tests (momentum, centre of mass, energy against work).

#include <string>
#include <vector>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/integrator.hpp"
#include "floatarm/core/robot_model.hpp"

namespace floatarm::core {

// Joint torques (n, N·m or N) applied from `time_s` until the next knot.
struct TorqueKnot {
  double time_s = 0.0;
  VecX torque;
};

struct OpenLoopSpec {
  VecX q0;                                // nq; empty = neutral configuration
  VecX v0;                                // nv; empty = at rest
  std::vector<TorqueKnot> torque_profile; // sorted by time; before the first knot τ = 0
  double duration_s = 1.0;
  double control_period_s = 0.005;        // torque hold (zero-order hold), s; the scenario default
  IntegratorOptions integrator;
  int sample_every = 1;                   // keep every k-th control period (and the last)
};

// Throws SpecError naming the field of `spec` that is invalid for `model`.
void validate_open_loop_spec(const RobotModel& model, const OpenLoopSpec& spec);

struct TrajectorySample {
  double time_s = 0.0;
  VecX q;                        // nq
  VecX v;                        // nv
  VecX torque;                   // n, applied over the period that starts here
  Vec3 end_effector_m;           // inertial frame
  Vec3 center_of_mass_m;         // inertial frame
  Momentum momentum;
  double kinetic_energy_J = 0.0;
  double joint_work_J = 0.0;     // ∫ τ·q̇_joints dt since t = 0 (exact under the hold: Σ τ_k·Δq_k)
};

enum class SimulationStatus { Completed, NumericalFailure };

struct OpenLoopResult {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  std::vector<TrajectorySample> samples;
};

OpenLoopResult simulate_open_loop(const RobotModel& model, const OpenLoopSpec& spec);

}  // namespace floatarm::core
