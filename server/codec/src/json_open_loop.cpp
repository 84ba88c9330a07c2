#include "floatarm/server/codec/json_open_loop.hpp"

#include "floatarm/server/codec/json_integrator.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_writer.hpp"

namespace floatarm::server::codec {
namespace {

core::TorqueKnot knot_from_json(const Json& value, const std::string& path, int joints) {
  ObjectReader in(value, path);
  core::TorqueKnot knot;
  knot.torque = core::VecX::Zero(joints);
  in.read_number("time_s", knot.time_s);
  in.read_vector("torque", knot.torque);
  in.finish();
  return knot;
}

// The OpenLoopSpec members of `in`; the core checks sizes, ranges and ordering.
core::OpenLoopSpec read_open_loop_members(ObjectReader& in, const LoadedModel& loaded) {
  const core::RobotModel& model = loaded.model;
  core::OpenLoopSpec spec;
  spec.q0 = loaded.default_configuration;
  spec.v0 = core::VecX::Zero(model.nv());
  spec.duration_s = kDefaultDuration_s;
  in.read_vector("q0", spec.q0);
  in.read_vector("v0", spec.v0);
  if (const Json* profile = in.get("torque_profile")) {
    const std::string path = in.path_of("torque_profile");
    read_array(*profile, path);
    for (std::size_t k = 0; k < profile->size(); ++k) {
      spec.torque_profile.push_back(
          knot_from_json((*profile)[k], element_path(path, k), model.num_links()));
    }
  }
  in.read_number("duration_s", spec.duration_s);
  in.read_number("control_period_s", spec.control_period_s);
  if (const Json* integrator = in.get("integrator")) {
    spec.integrator = with_prefix(in.path_of("integrator"),
                                  [&] { return integrator_options_from_json(*integrator); });
  }
  in.read_integer("sample_every", spec.sample_every);
  in.finish();
  core::validate_open_loop_spec(model, spec);
  return spec;
}

}  // namespace

core::OpenLoopSpec open_loop_spec_from_json(const Json& value, const LoadedModel& model) {
  ObjectReader in(value, "");
  return read_open_loop_members(in, model);
}

Json open_loop_spec_to_json(const core::OpenLoopSpec& spec) {
  Json profile = Json::array();
  for (const core::TorqueKnot& knot : spec.torque_profile) {
    profile.push_back(Json{{"time_s", knot.time_s}, {"torque", vector_to_json(knot.torque)}});
  }
  return Json{{"q0", vector_to_json(spec.q0)},
              {"v0", vector_to_json(spec.v0)},
              {"torque_profile", std::move(profile)},
              {"duration_s", spec.duration_s},
              {"control_period_s", spec.control_period_s},
              {"integrator", integrator_options_to_json(spec.integrator)},
              {"sample_every", spec.sample_every}};
}

OpenLoopInput open_loop_input_from_json(const Json& document) {
  ObjectReader in(document, "");
  const Json& model_json = in.require("model");
  LoadedModel model = with_prefix("model", [&] { return load_model(model_json); });
  core::OpenLoopSpec spec = read_open_loop_members(in, model);
  return OpenLoopInput{std::move(model), std::move(spec)};
}

}  // namespace floatarm::server::codec
