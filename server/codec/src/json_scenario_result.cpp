#include <cmath>
#include <limits>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_scenario.hpp"

namespace floatarm::server::codec {
namespace {

Json vector_json(const core::VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// A stored document is read back leniently: a member a document from an
// older version does not have keeps its default, and null (a non-finite
// number, JSON having none) is NaN.
double number_or_nan(const Json& object, const char* key, double fallback = 0.0) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  return it->is_number() ? it->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

template <class T>
T value_or(const Json& object, const char* key, T fallback) {
  const auto it = object.find(key);
  return it != object.end() && !it->is_null() ? it->get<T>() : fallback;
}

core::Termination termination_from_json(const Json& value) {
  return read_enum<core::Termination>(value, "termination",
                                      {{"reached", core::Termination::Reached},
                                       {"max_servos", core::Termination::MaxServos},
                                       {"unreachable", core::Termination::Unreachable},
                                       {"joint_limit", core::Termination::JointLimit},
                                       {"numerical_failure", core::Termination::NumericalFailure},
                                       {"stopped", core::Termination::Stopped}});
}

core::MovementResult movement_from_json(const Json& m, int position) {
  core::MovementResult out;
  out.index = value_or(m, "index", position);
  out.start_time_s = number_or_nan(m, "start_time_s");
  out.duration_s = number_or_nan(m, "duration_s");
  out.error_m = number_or_nan(m, "error_m");
  out.completed = value_or(m, "completed", true);
  out.eoc = value_or(m, "eoc", false);
  out.delta_e_percent = number_or_nan(m, "delta_e_percent");
  out.update_times_s = value_or(m, "update_times_s", std::vector<double>{});
  out.energy_J = number_or_nan(m, "energy_J");
  return out;
}

Json movement_to_json(const core::MovementResult& m) {
  return Json{{"index", m.index},
              {"servo", m.index > 0},
              {"start_time_s", m.start_time_s},
              {"duration_s", m.duration_s},
              {"completed", m.completed},
              {"error_m", number_or_null(m.error_m)},
              {"error_cm", number_or_null(100.0 * m.error_m)},
              {"eoc", m.eoc},
              {"delta_e_percent", m.delta_e_percent},
              {"num_updates", m.update_times_s.size()},
              {"update_times_s", m.update_times_s},
              {"energy_J", m.energy_J}};
}

}  // namespace

Json scenario_result_to_json(const core::ScenarioResult& r, bool with_trajectory) {
  Json out;
  out["termination"] = core::to_string(r.termination);
  out["termination_movement"] = r.termination_movement;
  out["message"] = r.message;
  out["errors_cm"] = r.errors_cm();  // ACC_e after each movement, as the paper's tables
  out["final_error_m"] = r.final_error_m;
  out["servos"] = r.servos();
  out["num_updates"] = r.num_updates;  // NUM_u
  out["energy_J"] = r.energy_J;        // EN_j
  out["base"] = {{"final_displacement_m", r.base.final_displacement_m},  // DIST_b
                 {"max_displacement_m", r.base.max_displacement_m},
                 {"final_rotation_rad", r.base.final_rotation_rad},
                 {"max_rotation_rad", r.base.max_rotation_rad},
                 {"peak_linear_acceleration_m_s2", r.base.peak_linear_acceleration_m_s2},
                 {"peak_angular_acceleration_rad_s2", r.base.peak_angular_acceleration_rad_s2}};
  out["simulated_time_s"] = r.simulated_time_s;
  Json movements = Json::array();
  for (const core::MovementResult& m : r.movements) movements.push_back(movement_to_json(m));
  out["movements"] = movements;
  if (with_trajectory) {
    Json samples = Json::array();
    for (const core::ScenarioSample& s : r.trajectory) {
      samples.push_back(Json{{"time_s", s.time_s},
                             {"movement", s.movement},
                             {"q", vector_json(s.q)},
                             {"v", vector_json(s.v)},
                             {"joint_desired", vector_json(s.joint_desired)},
                             {"joint_velocity_desired", vector_json(s.joint_velocity_desired)},
                             {"torque", vector_json(s.torque)},
                             {"end_effector_m", {s.end_effector_m.x(), s.end_effector_m.y(), s.end_effector_m.z()}}});
    }
    out["trajectory"] = samples;
  }
  return out;
}

core::ScenarioResult scenario_result_from_json(const Json& document) {
  core::ScenarioResult r;
  if (!document.is_object()) throw core::SpecError("", "a stored result must be an object");
  r.termination = termination_from_json(document.at("termination"));
  r.termination_movement = value_or(document, "termination_movement", 0);
  r.message = value_or(document, "message", std::string());
  r.final_error_m = number_or_nan(document, "final_error_m");
  r.num_updates = value_or(document, "num_updates", 0);
  r.energy_J = number_or_nan(document, "energy_J");
  if (const auto base = document.find("base"); base != document.end() && base->is_object()) {
    r.base.final_displacement_m = number_or_nan(*base, "final_displacement_m");
    r.base.max_displacement_m = number_or_nan(*base, "max_displacement_m");
    r.base.final_rotation_rad = number_or_nan(*base, "final_rotation_rad");
    r.base.max_rotation_rad = number_or_nan(*base, "max_rotation_rad");
    r.base.peak_linear_acceleration_m_s2 = number_or_nan(*base, "peak_linear_acceleration_m_s2");
    r.base.peak_angular_acceleration_rad_s2 =
        number_or_nan(*base, "peak_angular_acceleration_rad_s2");
  }
  r.simulated_time_s = number_or_nan(document, "simulated_time_s");
  if (const auto movements = document.find("movements"); movements != document.end()) {
    for (std::size_t i = 0; i < movements->size(); ++i) {
      r.movements.push_back(movement_from_json((*movements)[i], static_cast<int>(i)));
    }
  }
  // errors_cm, servos and each movement's error_cm, servo and num_updates are
  // derived from the members above, so they are not read.
  return r;
}

std::vector<std::string> scenario_trajectory_columns(const core::RobotModel& model) {
  std::vector<std::string> columns = {"time_s", "movement"};
  if (model.planar()) {
    columns.insert(columns.end(), {"base_x_m", "base_y_m", "base_phi_rad"});
  } else {
    columns.insert(columns.end(),
                   {"base_x_m", "base_y_m", "base_z_m", "base_qw", "base_qx", "base_qy", "base_qz"});
  }
  for (int i = 0; i < model.num_links(); ++i) {
    const bool revolute = model.link(i).joint == core::JointType::Revolute;
    const std::string unit = revolute ? "rad" : "m";
    const std::string joint = "joint" + std::to_string(i);
    columns.push_back(joint + "_q_desired_" + unit);
    columns.push_back(joint + "_q_" + unit);
    columns.push_back(joint + "_v_desired_" + unit + "_s");
    columns.push_back(joint + "_v_" + unit + "_s");
    columns.push_back(joint + "_torque_" + (revolute ? "Nm" : "N"));
  }
  columns.insert(columns.end(), {"end_effector_x_m", "end_effector_y_m", "end_effector_z_m"});
  return columns;
}

std::vector<double> scenario_trajectory_row(const core::RobotModel& model,
                                            const core::ScenarioSample& s) {
  const int n = model.num_links();
  const int base_coords = model.base_coords(), base_dofs = model.base_dofs();
  std::vector<double> row = {s.time_s, static_cast<double>(s.movement)};
  for (int k = 0; k < base_coords; ++k) row.push_back(s.q(k));
  for (int i = 0; i < n; ++i) {
    row.insert(row.end(), {s.joint_desired(i), s.q(base_coords + i), s.joint_velocity_desired(i),
                           s.v(base_dofs + i), s.torque(i)});
  }
  row.insert(row.end(), {s.end_effector_m.x(), s.end_effector_m.y(), s.end_effector_m.z()});
  return row;
}

void write_scenario_trajectory_csv(std::ostream& out, const core::ScenarioSpec& spec,
                                   const core::ScenarioResult& result) {
  const core::RobotModel model(spec.model);
  const std::vector<std::string> columns = scenario_trajectory_columns(model);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  for (const core::ScenarioSample& sample : result.trajectory) {
    const std::vector<double> row = scenario_trajectory_row(model, sample);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out << ',';
      // The movement number is an integer column.
      out << (c == 1 ? std::to_string(sample.movement) : format_number(row[c]));
    }
    out << '\n';
  }
}

}  // namespace floatarm::server::codec
