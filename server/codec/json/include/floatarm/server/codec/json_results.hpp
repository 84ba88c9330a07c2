#pragma once
// Simulation results as JSON (the names carry the units):
//   momentum: {"linear_kgm_s": [3], "angular_kgm2_s": [3]} (about the inertial origin)
//   sample:   {"time_s", "q", "v", "torque", "end_effector_m", "center_of_mass_m",
//              "momentum", "kinetic_energy_J", "joint_work_J"}
//   result:   {"status": "completed" | "numerical_failure", "message", "nq", "nv", "samples"}
// Non-finite values (after a numerical failure) are written as null.

#include <string>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/open_loop.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

Json momentum_to_json(const core::Momentum& momentum);
Json trajectory_sample_to_json(const core::TrajectorySample& sample);
std::string to_string(core::SimulationStatus status);  // "completed", "numerical_failure"
Json open_loop_result_to_json(const core::RobotModel& model, const core::OpenLoopResult& result);

}  // namespace floatarm::server::codec
