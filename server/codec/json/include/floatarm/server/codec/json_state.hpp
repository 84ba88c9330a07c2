#pragma once
// JSON <-> one state of the system: {"q": [nq], "v": [nv], "joint_torque": [n]}.
// q defaults to the model's default configuration, v and joint_torque to zero.
// For a spatial base q[3..6] is the base quaternion (w, x, y, z); it must not
// be zero and is normalised, as the simulation does.

#include "floatarm/core/types.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_model.hpp"

namespace floatarm::server::codec {

struct State {
  core::VecX q;             // nq
  core::VecX v;             // nv
  core::VecX joint_torque;  // n links, N·m (revolute) or N (prismatic)
};

// Errors are relative to `state` (`q: expected 5 values, got 4`).
State state_from_json(const Json& state, const LoadedModel& model);
Json state_to_json(const State& state);

}  // namespace floatarm::server::codec
