#pragma once
// JSON <-> core::IntegratorOptions:
// {"method": "rk4" | "dopri5", "substeps", "absolute_tolerance", "relative_tolerance"}.

#include "floatarm/core/integrator.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

// Decodes and validates (core::validate_integrator_options); errors relative to `options`.
core::IntegratorOptions integrator_options_from_json(const Json& options);
Json integrator_options_to_json(const core::IntegratorOptions& options);

}  // namespace floatarm::server::codec
