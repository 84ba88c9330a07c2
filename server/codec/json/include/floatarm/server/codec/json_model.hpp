#pragma once
// JSON <-> core::ModelSpec (docs/model-format.md). Field names are the C++
// names, so a path in an error reads the same in the JSON and in the core:
// `links[1].body.mass_kg`. Absent fields take the paper's set-up (§8.1);
// unknown fields, wrong types and non-finite numbers are SpecErrors. The
// physics (positive mass, definite inertia, proper rotations, ...) is checked
// by the core's RobotModel constructor, which load_model calls.

#include "floatarm/core/model_spec.hpp"
#include "floatarm/core/robot_model.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

// Decodes the structure of a model (full form or the {"paper": {...}}
// shorthand) without the physics checks. Errors are relative to `model`.
core::ModelSpec model_spec_from_json(const Json& model);

// The full form with every field written out; model_spec_from_json inverts it.
Json model_spec_to_json(const core::ModelSpec& spec);

// A validated model and the configuration a state or simulation starts from
// when it gives none: paper_initial_configuration for the paper shorthand,
// the neutral configuration (base at the origin, joints at zero) otherwise.
struct LoadedModel {
  core::RobotModel model;
  core::VecX default_configuration;  // nq
};

// model_spec_from_json + RobotModel validation; errors relative to `model`.
LoadedModel load_model(const Json& model);

}  // namespace floatarm::server::codec
