#pragma once
// A job's stored trajectory (docs/api.md, "Jobs"): the CSV's columns and rows,
// the arm as a polyline per row (base origin, each joint axis, end-effector;
// from core's kinematics, so a client needs no model), the target and the
// movements with their update instants. Decimated to a cap: every k-th sample
// with the last one kept, so a long run does not fill the disk.

#include <cstddef>
#include <string>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::service {

codec::Json trajectory_document(const core::ScenarioSpec& spec, const core::ScenarioResult& result,
                                std::size_t max_samples);
// The document's columns and rows as CSV (header line, then one line per row).
std::string trajectory_csv(const codec::Json& document);

}  // namespace floatarm::server::service
