#include "floatarm/server/codec/csv.hpp"

#include <charconv>

namespace floatarm::server::codec {
namespace {

using core::JointType;

void add_xyz(std::vector<std::string>& columns, const std::string& stem, const std::string& unit) {
  for (const char* axis : {"x", "y", "z"}) columns.push_back(stem + "_" + axis + "_" + unit);
}

void add_joints(std::vector<std::string>& columns, const core::RobotModel& model,
                const std::string& what, const char* revolute_unit, const char* prismatic_unit) {
  for (int i = 0; i < model.num_links(); ++i) {
    const bool revolute = model.link(i).joint == JointType::Revolute;
    columns.push_back("joint" + std::to_string(i) + "_" + what + "_" +
                      (revolute ? revolute_unit : prismatic_unit));
  }
}

void append(std::vector<double>& row, const Eigen::Ref<const core::VecX>& values) {
  row.insert(row.end(), values.data(), values.data() + values.size());
}

}  // namespace

std::string format_number(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

std::vector<std::string> trajectory_csv_columns(const core::RobotModel& model) {
  std::vector<std::string> columns{"time_s"};
  if (model.planar()) {
    columns.insert(columns.end(), {"base_x_m", "base_y_m", "base_phi_rad"});
  } else {
    columns.insert(columns.end(), {"base_x_m", "base_y_m", "base_z_m", "base_qw", "base_qx",
                                   "base_qy", "base_qz"});
  }
  add_joints(columns, model, "q", "rad", "m");
  if (model.planar()) {
    columns.insert(columns.end(), {"base_vx_m_s", "base_vy_m_s", "base_omega_rad_s"});
  } else {
    columns.insert(columns.end(), {"base_vx_m_s", "base_vy_m_s", "base_vz_m_s", "base_wx_rad_s",
                                   "base_wy_rad_s", "base_wz_rad_s"});
  }
  add_joints(columns, model, "v", "rad_s", "m_s");
  add_joints(columns, model, "torque", "Nm", "N");
  add_xyz(columns, "end_effector", "m");
  add_xyz(columns, "center_of_mass", "m");
  add_xyz(columns, "momentum_linear", "kgm_s");
  add_xyz(columns, "momentum_angular", "kgm2_s");
  columns.insert(columns.end(), {"kinetic_energy_J", "joint_work_J"});
  return columns;
}

void write_trajectory_csv(std::ostream& out, const core::RobotModel& model,
                          const std::vector<core::TrajectorySample>& samples) {
  const std::vector<std::string> columns = trajectory_csv_columns(model);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  std::vector<double> row;
  row.reserve(columns.size());
  for (const core::TrajectorySample& s : samples) {
    row.assign(1, s.time_s);
    append(row, s.q);
    append(row, s.v);
    append(row, s.torque);
    append(row, s.end_effector_m);
    append(row, s.center_of_mass_m);
    append(row, s.momentum.linear);
    append(row, s.momentum.angular);
    row.push_back(s.kinetic_energy_J);
    row.push_back(s.joint_work_J);
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << format_number(row[c]);
    out << '\n';
  }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace floatarm::server::codec
