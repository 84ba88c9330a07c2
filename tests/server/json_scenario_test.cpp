// The scenario codec: defaults are the paper's set-up, the round trip is
// exact, and every bad scenario is refused with the path of the field.

#include "floatarm/server/codec/json_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "spec_compare.hpp"

namespace floatarm::server::codec {
namespace {

core::ScenarioSpec parse(const std::string& text) { return scenario_from_json(parse_json(text)); }

std::string rejected_field(const std::string& text) {
  try {
    parse(text);
  } catch (const core::SpecError& e) {
    EXPECT_FALSE(e.message().empty()) << text;
    return e.field();
  }
  return "<accepted>";
}

TEST(JsonScenario, EmptyDocumentIsThePapersDefaultCase) {
  const core::ScenarioSpec spec = parse("{}");
  const core::ScenarioSpec defaults;
  testing::expect_spec_eq(spec.model, core::paper_model_spec(3.0));
  EXPECT_EQ(spec.target_m, defaults.target_m);
  EXPECT_EQ(spec.movement_time_s, 30.0);
  EXPECT_EQ(spec.servoing.movement_time_s, 6.0);
  EXPECT_EQ(spec.servoing.tolerance_m, 0.01);
  EXPECT_EQ(spec.servoing.max_servos, 5);
  EXPECT_TRUE(std::holds_alternative<core::HeuristicUpdates>(spec.schedule));
  EXPECT_EQ(spec.eoc.mode, core::EocMode::PaperRule);
}

TEST(JsonScenario, RoundTripIsExact) {
  core::ScenarioSpec spec;
  spec.model = core::paper_model_spec(25.0);
  spec.target_m = core::Vec3(-1.25, 0.5, 0.0);
  spec.q0 = core::VecX::Zero(5);
  spec.q0 << 0.1, -1.0, 0.05, 0.7, -1.4;
  spec.movement_time_s = 20.0;
  spec.servoing.max_servos = 3;
  spec.servoing.own_schedule = true;
  spec.servoing.schedule = core::FixedUpdates{60.0, 5.0, 95.0};
  spec.controller.omega_n = 7.5;
  spec.controller.update_offset = core::UpdateOffsetMode::None;
  spec.trajectory.max_joint_velocity = 0.2;
  core::HeuristicUpdates heuristic;
  heuristic.coefficients.a0 = 50.0;
  heuristic.coefficients.t_last = 97.0;
  heuristic.negative_shift = core::NegativeShift::ShiftLater;
  spec.schedule = heuristic;
  spec.eoc.mode = core::EocMode::Always;
  spec.eoc.gain = 0.5;
  spec.eoc.apply_at = core::EocApplication::MovementStart;
  spec.ik.enforce_joint_limits = true;
  spec.control_period_s = 0.004;
  spec.record.trajectory = true;
  const core::ScenarioSpec back = parse(format_json(scenario_to_json(spec)));
  testing::expect_spec_eq(back.model, spec.model);
  EXPECT_EQ(back.q0, spec.q0);
  EXPECT_EQ(back.target_m, spec.target_m);
  EXPECT_EQ(back.movement_time_s, spec.movement_time_s);
  EXPECT_EQ(back.servoing.max_servos, 3);
  ASSERT_TRUE(back.servoing.own_schedule);
  EXPECT_EQ(std::get<core::FixedUpdates>(back.servoing.schedule).every_percent, 5.0);
  EXPECT_EQ(back.controller.omega_n, 7.5);
  EXPECT_EQ(back.controller.update_offset, core::UpdateOffsetMode::None);
  EXPECT_EQ(back.trajectory.max_joint_velocity, 0.2);
  EXPECT_EQ(back.trajectory.max_movement_time_s, core::kInfinity);
  const auto& h = std::get<core::HeuristicUpdates>(back.schedule);
  EXPECT_EQ(h.coefficients.a0, 50.0);
  EXPECT_EQ(h.coefficients.t_last, 97.0);
  EXPECT_EQ(h.negative_shift, core::NegativeShift::ShiftLater);
  EXPECT_EQ(back.eoc.mode, core::EocMode::Always);
  EXPECT_EQ(back.eoc.gain, 0.5);
  EXPECT_EQ(back.eoc.apply_at, core::EocApplication::MovementStart);
  EXPECT_TRUE(back.ik.enforce_joint_limits);
  EXPECT_EQ(back.control_period_s, 0.004);
  EXPECT_TRUE(back.record.trajectory);
  // And the round trip of the round trip is the same text.
  EXPECT_EQ(format_json(scenario_to_json(back)), format_json(scenario_to_json(spec)));
}

TEST(JsonScenario, BadScenariosNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"controller": {"omega_n": 0}})", "controller.omega_n"},
      {R"({"controller": {"omega_n": "fast"}})", "controller.omega_n"},
      {R"({"controller": {"omega_n": "NaN"}})", "controller.omega_n"},
      {R"({"controller": {"omegan": 10}})", "controller.omegan"},
      {R"({"controler": {}})", "controler"},
      {R"({"target_m": [1]})", "target_m"},
      {R"({"target_m": [1, 2, 0.5]})", "target_m"},
      {R"({"target_m": "here"})", "target_m"},
      {R"({"movement_time_s": -30})", "movement_time_s"},
      {R"({"servoing": {"max_servos": 2.5}})", "servoing.max_servos"},
      {R"({"servoing": {"tolerance_m": -1}})", "servoing.tolerance_m"},
      {R"({"servoing": {"schedule": {"type": "fixed", "every_percent": 0}}})", "servoing.schedule.every_percent"},
      {R"({"schedule": {"type": "sometimes"}})", "schedule.type"},
      {R"({"schedule": {"at_percent": 80}})", "schedule.type"},
      {R"({"schedule": {"type": "single", "at_percent": 120}})", "schedule.at_percent"},
      {R"({"schedule": {"type": "single", "every_percent": 1}})", "schedule.every_percent"},
      {R"({"schedule": {"type": "heuristic", "coefficients": {"divisor": 0}}})", "schedule.coefficients.divisor"},
      {R"({"schedule": {"type": "heuristic", "coefficients": {"a9": 1}}})", "schedule.coefficients.a9"},
      {R"({"schedule": {"type": "explicit"}})", "schedule.at_percent"},
      {R"({"schedule": {"type": "explicit", "at_percent": [50, 101]}})", "schedule.at_percent[1]"},
      {R"({"schedule": {"type": "explicit", "at_percent": [50, "x"]}})", "schedule.at_percent[1]"},
      {R"({"schedule": {"type": "explicit", "at_percent": 50}})", "schedule.at_percent"},
      {R"({"schedule": {"type": "explicit", "at_percent": [50], "every_percent": 1}})", "schedule.every_percent"},
      {R"({"eoc": {"mode": "sometimes"}})", "eoc.mode"},
      {R"({"eoc": {"gain": 2}})", "eoc.gain"},
      {R"({"ik": {"enforce_joint_limits": "yes"}})", "ik.enforce_joint_limits"},
      {R"({"model": {"links": [{"body": {"mass_kg": -100}}]}})", "model.links[0].body.mass_kg"},
      {R"({"model": {"paper": {"mass_ratio": 0}}})", "model.paper.mass_ratio"},
      {R"({"initial_state": {"q": [0, 0, 0]}})", "initial_state.q"},
      {R"({"initial_state": {"q": [0, 0, 0, 1, "x"]}})", "initial_state.q[4]"},
      {R"({"control_period_s": 0})", "control_period_s"},
      {R"({"integrator": {"method": "euler"}})", "integrator.method"},
      {R"({"record": {"sample_period_s": 0}})", "record.sample_period_s"},
      {R"({"trajectory": {"max_joint_velocity": -1}})", "trajectory.max_joint_velocity"},
      {R"({"mass_ratio_estimate": -2})", "mass_ratio_estimate"},
  };
  for (const auto& [text, field] : cases) EXPECT_EQ(rejected_field(text), field) << text;
}

TEST(JsonScenario, ResultCarriesTheIndicesAndTheTrajectoryCsvHasOneRowPerSample) {
  core::ScenarioSpec spec = parse(R"({"target_m": [1, 1], "movement_time_s": 8,
                                      "servoing": {"max_servos": 1, "movement_time_s": 3},
                                      "record": {"trajectory": true, "sample_period_s": 0.5}})");
  const core::ScenarioResult result = core::run_scenario(spec);
  const Json json = scenario_result_to_json(result, true);
  EXPECT_EQ(json["termination"], core::to_string(result.termination));
  EXPECT_EQ(json["movements"].size(), result.movements.size());
  EXPECT_EQ(json["errors_cm"].size(), result.errors_cm().size());
  EXPECT_EQ(json["num_updates"], result.num_updates);
  EXPECT_EQ(json["trajectory"].size(), result.trajectory.size());
  std::ostringstream csv;
  write_scenario_trajectory_csv(csv, spec, result);
  const std::string text = csv.str();
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), result.trajectory.size() + 1);
  EXPECT_EQ(text.rfind("time_s,movement,base_x_m,base_y_m,base_phi_rad,joint0_q_desired_rad", 0), 0u);
}

// Every member of a result, compared with a NaN equal to a NaN.
void expect_same_number(double a, double b, const std::string& what) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b)) << what;
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

void expect_same_result(const core::ScenarioResult& a, const core::ScenarioResult& b) {
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.termination_movement, b.termination_movement);
  EXPECT_EQ(a.message, b.message);
  expect_same_number(a.final_error_m, b.final_error_m, "final_error_m");
  expect_same_number(a.energy_J, b.energy_J, "energy_J");
  EXPECT_EQ(a.num_updates, b.num_updates);
  expect_same_number(a.base.final_displacement_m, b.base.final_displacement_m, "base");
  expect_same_number(a.base.max_displacement_m, b.base.max_displacement_m, "base");
  expect_same_number(a.base.final_rotation_rad, b.base.final_rotation_rad, "base");
  expect_same_number(a.base.max_rotation_rad, b.base.max_rotation_rad, "base");
  expect_same_number(a.base.peak_linear_acceleration_m_s2, b.base.peak_linear_acceleration_m_s2,
                     "base");
  expect_same_number(a.base.peak_angular_acceleration_rad_s2,
                     b.base.peak_angular_acceleration_rad_s2, "base");
  expect_same_number(a.simulated_time_s, b.simulated_time_s, "simulated_time_s");
  ASSERT_EQ(a.movements.size(), b.movements.size());
  for (std::size_t i = 0; i < a.movements.size(); ++i) {
    const core::MovementResult &m = a.movements[i], &n = b.movements[i];
    EXPECT_EQ(m.index, n.index);
    expect_same_number(m.start_time_s, n.start_time_s, "start_time_s");
    expect_same_number(m.duration_s, n.duration_s, "duration_s");
    expect_same_number(m.error_m, n.error_m, "error_m");
    EXPECT_EQ(m.completed, n.completed);
    EXPECT_EQ(m.eoc, n.eoc);
    expect_same_number(m.delta_e_percent, n.delta_e_percent, "delta_e_percent");
    EXPECT_EQ(m.update_times_s, n.update_times_s);
    expect_same_number(m.energy_J, n.energy_J, "energy_J");
  }
  EXPECT_EQ(a.errors_cm().size(), b.errors_cm().size());
  EXPECT_EQ(a.servos(), b.servos());
}

TEST(JsonScenario, AStoredResultReadsBackWhole) {
  // Servoing with EOC, a reached target and one outside the workspace (a
  // movement that did not complete, NaN error): every member is exercised.
  for (const char* text :
       {R"({"target_m": [1, 1], "movement_time_s": 8, "eoc": {"mode": "always"},
            "servoing": {"max_servos": 2, "movement_time_s": 3}})",
        R"({"target_m": [5, 0], "movement_time_s": 5})"}) {
    const core::ScenarioResult result = core::run_scenario(parse(text));
    const std::string stored = scenario_result_to_json(result, false).dump();
    const core::ScenarioResult back = scenario_result_from_json(parse_json(stored));
    expect_same_result(result, back);
    // Written again, the document is the same text.
    EXPECT_EQ(scenario_result_to_json(back, false).dump(), stored);
  }
}

TEST(JsonScenario, AStoredResultFromAnOlderVersionKeepsDefaultsForWhatItLacks) {
  const core::ScenarioResult r = scenario_result_from_json(parse_json(
      R"({"termination": "max_servos", "final_error_m": null, "num_updates": 7, "energy_J": 2.5,
          "movements": [{"error_m": 0.25, "completed": true, "updates": 7, "energy_J": 2.5}]})"));
  EXPECT_EQ(r.termination, core::Termination::MaxServos);
  EXPECT_TRUE(std::isnan(r.final_error_m));
  EXPECT_EQ(r.num_updates, 7);
  ASSERT_EQ(r.movements.size(), 1u);
  EXPECT_EQ(r.movements[0].error_m, 0.25);
  EXPECT_TRUE(r.movements[0].completed);
  EXPECT_TRUE(r.movements[0].update_times_s.empty());
  EXPECT_EQ(r.errors_cm(), std::vector<double>{25.0});
  EXPECT_THROW(scenario_result_from_json(parse_json(R"({"termination": "lost"})")),
               core::SpecError);
}

// The nine members, in HeuristicCoefficients' order; a bad one is reported in
// that order too, whatever the document's.
TEST(JsonSchedule, CoefficientsAreTheNineMembersInOrder) {
  EXPECT_EQ(coefficients_to_json(core::HeuristicCoefficients{}).dump(),
            R"({"a0":55.0,"a1":35.0,"a2":15.0,"k0":1.2,"k1":0.002,"c0":25.0,"c1":60.0,)"
            R"("divisor":20.0,"t_last":96.0})");
  const core::HeuristicCoefficients c =
      coefficients_from_json(parse_json(R"({"t_last": 97, "divisor": 10, "a0": 50})"));
  EXPECT_EQ(c.t_last, 97.0);
  EXPECT_EQ(c.divisor, 10.0);
  EXPECT_EQ(c.a0, 50.0);
  EXPECT_EQ(c.k1, 0.002);
  try {
    coefficients_from_json(parse_json(R"({"t_last": "x", "a1": "y"})"));
    ADD_FAILURE() << "no error";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "a1");
  }
}

TEST(JsonSchedule, RoundTripsEverySchedule) {
  for (const core::UpdateSchedule& schedule :
       {core::UpdateSchedule{core::NoUpdates{}}, core::UpdateSchedule{core::SingleUpdate{72.5}},
        core::UpdateSchedule{core::FixedUpdates{60, 2.5, 97.5}}, core::UpdateSchedule{core::HeuristicUpdates{}},
        core::UpdateSchedule{core::ExplicitUpdates{{90.0, 70.125, 96.0}}},
        core::UpdateSchedule{core::ExplicitUpdates{}}}) {
    const core::UpdateSchedule back = schedule_from_json(parse_json(format_json(schedule_to_json(schedule))));
    EXPECT_EQ(back.index(), schedule.index());
    EXPECT_EQ(format_json(schedule_to_json(back)), format_json(schedule_to_json(schedule)));
  }
}

}  // namespace
}  // namespace floatarm::server::codec
