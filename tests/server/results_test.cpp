// Results as JSON and CSV: shapes, names with units, and numbers that read
// back exactly. The values come from the core, run here.

#include <gtest/gtest.h>

#include <sstream>

#include "floatarm/core/open_loop.hpp"
#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_results.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

using core::VecX;

core::OpenLoopResult short_run(const core::RobotModel& model) {
  core::OpenLoopSpec spec;
  spec.duration_s = 0.1;
  spec.control_period_s = 0.01;
  spec.sample_every = 3;
  spec.torque_profile = {{0.0, VecX::Constant(model.num_links(), 20.0)}};
  return core::simulate_open_loop(model, spec);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(Results, MomentumNamesCarryUnits) {
  core::Momentum m;
  m.linear = core::Vec3(1, 2, 3);
  m.angular = core::Vec3(4, 5, 6);
  const Json json = momentum_to_json(m);
  EXPECT_EQ(json["linear_kgm_s"], Json::array({1.0, 2.0, 3.0}));
  EXPECT_EQ(json["angular_kgm2_s"], Json::array({4.0, 5.0, 6.0}));
}

TEST(Results, OpenLoopResultJson) {
  const core::RobotModel model(core::paper_model_spec());
  const core::OpenLoopResult result = short_run(model);
  const Json json = parse_json(format_json(open_loop_result_to_json(model, result)));
  EXPECT_EQ(json["status"], "completed");
  EXPECT_EQ(json["nq"], 5);
  ASSERT_EQ(json["samples"].size(), result.samples.size());
  for (std::size_t k = 0; k < result.samples.size(); ++k) {
    const Json& s = json["samples"][k];
    EXPECT_EQ(s["time_s"].get<double>(), result.samples[k].time_s);
    EXPECT_EQ(s["q"].size(), 5u);
    EXPECT_EQ(s["v"].size(), 5u);
    EXPECT_EQ(s["torque"].size(), 2u);
    EXPECT_EQ(s["end_effector_m"].size(), 3u);
    EXPECT_EQ(s["kinetic_energy_J"].get<double>(), result.samples[k].kinetic_energy_J);
    EXPECT_EQ(s["joint_work_J"].get<double>(), result.samples[k].joint_work_J);
    EXPECT_EQ(s["momentum"]["angular_kgm2_s"][2].get<double>(),
              result.samples[k].momentum.angular.z());
  }
}

TEST(Results, CsvColumnsForPlanarAndSpatialModels) {
  const core::RobotModel planar(core::paper_model_spec());
  const std::vector<std::string> p = trajectory_csv_columns(planar);
  EXPECT_EQ(p.front(), "time_s");
  EXPECT_EQ(p[1], "base_x_m");
  EXPECT_EQ(p[3], "base_phi_rad");
  EXPECT_EQ(p[4], "joint0_q_rad");
  EXPECT_EQ(p[8], "base_omega_rad_s");
  EXPECT_EQ(p[10], "joint1_v_rad_s");
  EXPECT_EQ(p[11], "joint0_torque_Nm");
  EXPECT_EQ(p.back(), "joint_work_J");
  EXPECT_EQ(p.size(), 1u + 5 + 5 + 2 + 4 * 3 + 2);

  core::ModelSpec spec = core::paper_model_spec();
  spec.base.type = core::BaseType::Spatial;
  spec.links[1].joint = core::JointType::Prismatic;
  const core::RobotModel spatial(spec);
  const std::vector<std::string> s = trajectory_csv_columns(spatial);
  EXPECT_EQ(s[4], "base_qw");
  EXPECT_EQ(s[9], "joint1_q_m");
  EXPECT_EQ(s.size(), 1u + 9 + 8 + 2 + 4 * 3 + 2);
  EXPECT_NE(std::find(s.begin(), s.end(), "joint1_torque_N"), s.end());
}

TEST(Results, CsvRowsMatchTheSamples) {
  const core::RobotModel model(core::paper_model_spec());
  const core::OpenLoopResult result = short_run(model);
  std::ostringstream out;
  write_trajectory_csv(out, model, result.samples);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  EXPECT_EQ(header, trajectory_csv_columns(model));
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    ASSERT_EQ(cells.size(), header.size());
    const core::TrajectorySample& sample = result.samples[rows];
    EXPECT_EQ(std::stod(cells[0]), sample.time_s);
    EXPECT_EQ(std::stod(cells[4]), sample.q(3));  // joint0_q_rad, exactly
    EXPECT_EQ(std::stod(cells.back()), sample.joint_work_J);
    ++rows;
  }
  EXPECT_EQ(rows, result.samples.size());
}

TEST(Results, NumbersReadBackExactly) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.0, 1e-6 * 100.0 / 3.0}) {
    EXPECT_EQ(std::stod(format_number(x)), x);
  }
  EXPECT_EQ(format_number(2.0), "2");
}

}  // namespace
}  // namespace floatarm::server::codec
