#pragma once
// Sampled trajectories as CSV: one header row of column names with units,
// then one row per sample, numbers in the shortest form that reads back to
// the same double (non-finite values as "nan"/"inf").
//
// Columns (n links; joint i counts from 0 like the JSON paths links[i]):
//   time_s,
//   planar base  base_x_m, base_y_m, base_phi_rad,
//   spatial base base_x_m, base_y_m, base_z_m, base_qw, base_qx, base_qy, base_qz,
//   joint positions  joint<i>_q_rad | joint<i>_q_m,
//   planar base  base_vx_m_s, base_vy_m_s, base_omega_rad_s,
//   spatial base base_vx_m_s, base_vy_m_s, base_vz_m_s (inertial frame),
//                base_wx_rad_s, base_wy_rad_s, base_wz_rad_s (base frame),
//   joint velocities joint<i>_v_rad_s | joint<i>_v_m_s,
//   joint<i>_torque_Nm | joint<i>_torque_N,
//   end_effector_{x,y,z}_m, center_of_mass_{x,y,z}_m,
//   momentum_linear_{x,y,z}_kgm_s, momentum_angular_{x,y,z}_kgm2_s,
//   kinetic_energy_J, joint_work_J

#include <ostream>
#include <string>
#include <vector>

#include "floatarm/core/open_loop.hpp"
#include "floatarm/core/robot_model.hpp"

namespace floatarm::server::codec {

std::vector<std::string> trajectory_csv_columns(const core::RobotModel& model);
void write_trajectory_csv(std::ostream& out, const core::RobotModel& model,
                          const std::vector<core::TrajectorySample>& samples);
// The shortest decimal form that reads back as `value`.
std::string format_number(double value);
// A CSV field: quoted (quotes doubled) when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& text);

}  // namespace floatarm::server::codec
