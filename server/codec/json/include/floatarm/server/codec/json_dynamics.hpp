#pragma once
// The input and output documents of `floatarm dynamics` (docs/cli.md).
// Input:  {"model": {...}, "states": [{"q", "v", "joint_torque"}, ...]}
// Output: {"nq", "nv", "states": [{"acceleration", "bias", "mass_matrix"?,
//          "kinetic_energy_J", "momentum", "center_of_mass_m", "end_effector_m"}]}

#include <optional>
#include <vector>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_model.hpp"
#include "floatarm/server/codec/json_state.hpp"

namespace floatarm::server::codec {

struct DynamicsInput {
  LoadedModel model;
  std::vector<State> states;  // at least one
};

// Errors are relative to the document (`model.base.body.mass_kg`, `states[1].v`).
DynamicsInput dynamics_input_from_json(const Json& document);

// What the dynamics of one state evaluate to.
struct StateDynamics {
  core::VecX acceleration;                // v̇ (nv): m/s², rad/s² by coordinate
  core::VecX bias;                        // N(q, v) (nv): N, N·m by coordinate
  std::optional<core::MatX> mass_matrix;  // M(q) (nv x nv), when asked for
  double kinetic_energy_J = 0.0;
  core::Momentum momentum;
  core::Vec3 center_of_mass_m = core::Vec3::Zero();  // inertial frame
  core::Vec3 end_effector_m = core::Vec3::Zero();    // inertial frame
};

Json dynamics_output_to_json(const core::RobotModel& model,
                             const std::vector<StateDynamics>& results);

}  // namespace floatarm::server::codec
