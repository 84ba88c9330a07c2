#include "floatarm/server/codec/json_integrator.hpp"

#include "floatarm/server/codec/json_reader.hpp"

namespace floatarm::server::codec {

using core::IntegratorKind;

core::IntegratorOptions integrator_options_from_json(const Json& value) {
  ObjectReader in(value, "");
  core::IntegratorOptions options;
  if (const Json* method = in.get("method")) {
    options.kind = read_enum<IntegratorKind>(
        *method, "method",
        {{"rk4", IntegratorKind::RungeKutta4}, {"dopri5", IntegratorKind::DormandPrince5}});
  }
  in.read_integer("substeps", options.substeps);
  in.read_number("absolute_tolerance", options.absolute_tolerance);
  in.read_number("relative_tolerance", options.relative_tolerance);
  in.finish();
  core::validate_integrator_options(options);
  return options;
}

Json integrator_options_to_json(const core::IntegratorOptions& options) {
  return Json{{"method", core::to_string(options.kind)},
              {"substeps", options.substeps},
              {"absolute_tolerance", options.absolute_tolerance},
              {"relative_tolerance", options.relative_tolerance}};
}

}  // namespace floatarm::server::codec
