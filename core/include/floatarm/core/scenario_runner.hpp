#pragma once
// The paper's motion-control method for one scenario (§4–10): a first movement
// with inverse-kinematics updates at the scheduled instants, then endpoint
// servoing (EPS) until the tolerance, the servo limit, a singularity or a joint
// limit, with endpoint overcompensation (EOC) as configured.
//
// Each movement: measure the base, solve the IK for the (overcompensated)
// target with the base taken as fixed, plan a quintic per joint to the solution
// (time-scaled to the velocity limit), then servo the joints along it with the
// PD(ID) law; at each update instant measure again, re-solve and replan to the
// new final angles with matching boundary conditions, keeping the final time.
// The run is a pure function of the spec: same spec, same bits.

#include "floatarm/core/cancellation.hpp"
#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"

namespace floatarm::core {

// What the caller bounds a run by; the defaults bound nothing.
struct RunLimits {
  // Checked before each movement and between control periods (one relaxed atomic load):
  // once cancelled, the run ends within one control period's computation,
  // Termination::Stopped.
  const CancellationToken* stop = nullptr;
  // Simulated time, s: a movement that would end past it is not started and the run ends
  // Termination::Stopped. A spec within check_simulated_time (simulated_time.hpp) never
  // meets it unless velocity time scaling (§5) stretches its movements.
  double max_simulated_time_s = kInfinity;
};

// Validates `spec` (throws SpecError naming the field) and runs it. Runtime
// outcomes (unreachable target, joint limit, numerical failure, a stop) are
// statuses on the result, never exceptions.
ScenarioResult run_scenario(const ScenarioSpec& spec, const RunLimits& limits = {});

}  // namespace floatarm::core
