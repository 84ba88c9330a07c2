#pragma once
// JSON <-> core::UpdateSchedule (docs/scenario.md, "schedule"):
//   {"type": "none"}
//   {"type": "single", "at_percent": 80}
//   {"type": "fixed", "start_percent": 80, "every_percent": 2.5, "until_percent": 96}
//   {"type": "heuristic", "coefficients": {"a0": 55, ...}, "negative_shift": "stretch"}
// Absent members take the defaults of update_schedule.hpp; the values are
// validated by core::validate (errors relative to `schedule`).

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

core::UpdateSchedule schedule_from_json(const Json& schedule);
Json schedule_to_json(const core::UpdateSchedule& schedule);

core::HeuristicCoefficients coefficients_from_json(const Json& coefficients);
// "stretch" | "shift_later" (eq 50's negative shift), at `path`.
core::NegativeShift negative_shift_from_json(const Json& value, const std::string& path);
Json coefficients_to_json(const core::HeuristicCoefficients& coefficients);

}  // namespace floatarm::server::codec
