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

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"

namespace floatarm::core {

// Validates `spec` (throws SpecError naming the field) and runs it. Runtime
// outcomes (unreachable target, joint limit, numerical failure) are statuses
// on the result, never exceptions.
ScenarioResult run_scenario(const ScenarioSpec& spec);

}  // namespace floatarm::core
