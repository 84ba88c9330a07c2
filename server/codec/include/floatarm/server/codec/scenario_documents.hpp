#pragma once
// Scenarios and their results as the text the store keeps and the API sends
// (the JSON of docs/scenario.md), for callers that see no JSON library (the
// service). Decoders throw ParseError for text that is not JSON and
// core::SpecError, naming the field, for a document they refuse.

#include <cstddef>
#include <string>
#include <string_view>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"

namespace floatarm::server::codec {

// A scenario document, decoded and validated.
core::ScenarioSpec decode_scenario(std::string_view text);
// Every field written out (compact): decode_scenario(encode_scenario(s)) == s.
std::string encode_scenario(const core::ScenarioSpec& spec);

// The result without its trajectory, as a job's `result` and a sweep point's
// stored result; decode_scenario_result reads it back whole.
std::string encode_scenario_result(const core::ScenarioResult& result);
core::ScenarioResult decode_scenario_result(std::string_view text);

// What list views show of a finished job: termination, final error, the
// error after each movement (cm), servos, NUM_u and EN_j.
std::string encode_job_summary(const core::ScenarioResult& result);

// A job's stored trajectory (docs/api.md, "Jobs"): the CSV's columns and
// rows, the arm as a polyline per row (base origin, each joint axis,
// end-effector), the target and the movements with their update instants.
// Decimated to `max_samples`: every k-th sample, the last one kept.
std::string encode_trajectory(const core::ScenarioSpec& spec, const core::ScenarioResult& result,
                              std::size_t max_samples);
// That document's columns and rows as CSV (a header line, then one line per row).
std::string trajectory_csv(std::string_view trajectory_document);

}  // namespace floatarm::server::codec
