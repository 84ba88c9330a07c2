#include "floatarm/server/codec/json_results.hpp"

#include "floatarm/server/codec/json_writer.hpp"

namespace floatarm::server::codec {

Json momentum_to_json(const core::Momentum& momentum) {
  return Json{{"linear_kgm_s", vec3_to_json(momentum.linear)},
              {"angular_kgm2_s", vec3_to_json(momentum.angular)}};
}

Json trajectory_sample_to_json(const core::TrajectorySample& sample) {
  return Json{{"time_s", sample.time_s},
              {"q", vector_to_json(sample.q)},
              {"v", vector_to_json(sample.v)},
              {"torque", vector_to_json(sample.torque)},
              {"end_effector_m", vec3_to_json(sample.end_effector_m)},
              {"center_of_mass_m", vec3_to_json(sample.center_of_mass_m)},
              {"momentum", momentum_to_json(sample.momentum)},
              {"kinetic_energy_J", sample.kinetic_energy_J},
              {"joint_work_J", sample.joint_work_J}};
}

std::string to_string(core::SimulationStatus status) {
  return status == core::SimulationStatus::Completed ? "completed" : "numerical_failure";
}

Json open_loop_result_to_json(const core::RobotModel& model, const core::OpenLoopResult& result) {
  Json samples = Json::array();
  for (const core::TrajectorySample& sample : result.samples) {
    samples.push_back(trajectory_sample_to_json(sample));
  }
  return Json{{"status", to_string(result.status)},
              {"message", result.message},
              {"nq", model.nq()},
              {"nv", model.nv()},
              {"samples", std::move(samples)}};
}

}  // namespace floatarm::server::codec
