#pragma once
// JSON <-> core::ScenarioSpec and core::ScenarioResult (docs/scenario.md).
// One scenario document holds everything a run needs; every field has a unit
// in its name or in the doc, and a default (the paper's set-up). Unknown
// fields are rejected; every error names the field path
// (`controller.omega_n: must be a finite number > 0`). The same codec serves
// the CLI (`floatarm run`) and, later, the HTTP API.

#include <ostream>
#include <string>
#include <vector>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

// Decodes and validates (core::validate_scenario). Throws core::SpecError.
core::ScenarioSpec scenario_from_json(const Json& scenario);

// Every field written out; scenario_from_json(scenario_to_json(s)) == s.
Json scenario_to_json(const core::ScenarioSpec& spec);

// The result without the trajectory (summary and indices), or with it.
Json scenario_result_to_json(const core::ScenarioResult& result, bool with_trajectory);
// A stored result (written by scenario_result_to_json without the trajectory)
// read back whole: scenario_result_from_json(scenario_result_to_json(r)) == r
// but for non-finite numbers, which come back as NaN. Members absent from a
// document an older version wrote keep their defaults.
core::ScenarioResult scenario_result_from_json(const Json& document);

// The sampled trajectory as CSV (columns in docs/scenario.md); `model` sets
// the base columns (planar: x, y, φ; spatial: x, y, z and the quaternion).
// The trajectory table: its columns (as above) and one row of values per sample.
std::vector<std::string> scenario_trajectory_columns(const core::RobotModel& model);
std::vector<double> scenario_trajectory_row(const core::RobotModel& model,
                                            const core::ScenarioSample& sample);
void write_scenario_trajectory_csv(std::ostream& out, const core::ScenarioSpec& spec,
                                   const core::ScenarioResult& result);

}  // namespace floatarm::server::codec
