#include "floatarm/server/codec/json_dynamics.hpp"

#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_results.hpp"
#include "floatarm/server/codec/json_writer.hpp"

namespace floatarm::server::codec {

DynamicsInput dynamics_input_from_json(const Json& document) {
  ObjectReader in(document, "");
  const Json& model_json = in.require("model");
  LoadedModel model = with_prefix("model", [&] { return load_model(model_json); });
  const Json& states = read_array(in.require("states"), "states");
  if (states.empty()) throw core::SpecError("states", "needs at least one state");
  std::vector<State> decoded;
  for (std::size_t i = 0; i < states.size(); ++i) {
    decoded.push_back(
        with_prefix(element_path("states", i), [&] { return state_from_json(states[i], model); }));
  }
  in.finish();
  return DynamicsInput{std::move(model), std::move(decoded)};
}

Json dynamics_output_to_json(const core::RobotModel& model,
                             const std::vector<StateDynamics>& results) {
  Json states = Json::array();
  for (const StateDynamics& r : results) {
    Json state{{"acceleration", vector_to_json(r.acceleration)}, {"bias", vector_to_json(r.bias)}};
    if (r.mass_matrix) state["mass_matrix"] = matrix_to_json(*r.mass_matrix);
    state["kinetic_energy_J"] = r.kinetic_energy_J;
    state["momentum"] = momentum_to_json(r.momentum);
    state["center_of_mass_m"] = vec3_to_json(r.center_of_mass_m);
    state["end_effector_m"] = vec3_to_json(r.end_effector_m);
    states.push_back(std::move(state));
  }
  return Json{{"nq", model.nq()}, {"nv", model.nv()}, {"states", std::move(states)}};
}

}  // namespace floatarm::server::codec
