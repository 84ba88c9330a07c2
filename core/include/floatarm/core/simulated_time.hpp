#pragma once
// How much simulated time a scenario can take, known from its spec before it
// runs: what a server's budget of simulated time per scenario is checked
// against (docs/api.md, "Simulated-time budget").
//
// A run is the first movement, then up to servoing.max_servos endpoint servos
// (EPS, §8.3, §10), each planned in whole control periods (§6: the servo holds
// its torque over a period). The worst case runs every servo: EPS stops early
// only when the tolerance is met or a movement fails. Each movement lasts its
// nominal time, shortened to trajectory.max_movement_time_s when that is set,
// unless velocity time scaling (§5, time_scaling.hpp) stretches it: how far it
// stretches depends on the joint travel of IK solutions found during the run,
// so for a spec with a speed limit the bound is the time before stretching and
// the runner enforces the budget per movement (RunLimits, scenario_runner.hpp).

#include "floatarm/core/scenario.hpp"

namespace floatarm::core {

// A movement of `duration_s` in whole control periods, as the runner plans it:
// round(duration / period), at least one.
long movement_periods(double duration_s, double control_period_s);

struct SimulatedTimeBound {
  double first_movement_s = 0.0;  // movement 1, s (whole control periods)
  double servo_movement_s = 0.0;  // each endpoint servo, s
  int servos = 0;                 // servoing.max_servos: EPS may use every one
  // first + servos × servo, accumulated movement by movement as the runner
  // accumulates its time, so a run within the bound is within it bit for bit.
  double total_s = 0.0;
  // Velocity time scaling (§5) may stretch movements past their planned time:
  // a finite trajectory.max_joint_velocity or joint limits.velocity_max.
  bool stretchable = false;
};

// The spec must be valid (validate_scenario).
SimulatedTimeBound simulated_time_bound(const ScenarioSpec& spec);

// Throws SpecError (Kind::OverLimit) when the bound passes `budget_s`, naming
// the field that makes the run too long: `movement_time_s` when the first
// movement alone passes it, `servoing.max_servos` when one servo would still
// fit (the message says how many do), else `servoing.movement_time_s`. The
// message states the worst case and the budget.
void check_simulated_time(const ScenarioSpec& spec, double budget_s);

}  // namespace floatarm::core
