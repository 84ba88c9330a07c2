#pragma once
// JSON <-> core::OpenLoopSpec, with the member names of the C++ struct:
// {"q0", "v0", "torque_profile": [{"time_s", "torque"}], "duration_s",
//  "control_period_s", "integrator": {...}, "sample_every"}.
// q0 defaults to the model's default configuration (the paper's start for
// the paper shorthand), v0 to rest, duration_s to the paper's 30 s movement.

#include "floatarm/core/open_loop.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_model.hpp"

namespace floatarm::server::codec {

inline constexpr double kDefaultDuration_s = 30.0;  // the paper's first movement (§8)

// Decodes and validates (core::validate_open_loop_spec); errors relative to `spec`.
core::OpenLoopSpec open_loop_spec_from_json(const Json& spec, const LoadedModel& model);
Json open_loop_spec_to_json(const core::OpenLoopSpec& spec);

// The input of `floatarm simulate`: {"model": {...}, <OpenLoopSpec members>}.
struct OpenLoopInput {
  LoadedModel model;
  core::OpenLoopSpec spec;
};

// Errors are relative to the document (`model.links[0].length_m`, `duration_s`).
OpenLoopInput open_loop_input_from_json(const Json& document);

}  // namespace floatarm::server::codec
