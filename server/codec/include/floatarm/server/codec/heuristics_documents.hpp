#pragma once
// POST /api/v1/heuristics (docs/api.md): the §9.1 heuristic's quantities
// (eqs 43–50) for given mass ratios, distances and coefficients.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/update_schedule.hpp"

namespace floatarm::server::codec {

struct HeuristicsPoint {
  double mass_ratio = 0.0;       // R_M
  double delta_e_percent = 0.0;  // Δe, percent of the arm length, in [0, 200]
};

struct HeuristicsRequest {
  core::HeuristicCoefficients coefficients;  // the paper's unless given
  core::NegativeShift negative_shift = core::NegativeShift::Stretch;
  std::vector<HeuristicsPoint> points;
};

// {"coefficients": {...}, "negative_shift": "stretch" | "shift_later",
//  "points": [{"mass_ratio", "delta_e_percent"}, ...]}; at most `max_points`
// points. Throws ParseError or core::SpecError naming the field.
HeuristicsRequest decode_heuristics_request(std::string_view text, std::size_t max_points);

struct HeuristicsAnswer {
  core::HeuristicCoefficients coefficients;
  std::vector<HeuristicsPoint> points;
  std::vector<core::HeuristicSequence> sequences;  // one per point
};

std::string encode_heuristics(const HeuristicsAnswer& answer);

}  // namespace floatarm::server::codec
