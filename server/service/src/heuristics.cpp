// POST /api/v1/heuristics: the §9.1 heuristic's quantities (eqs 43–50) for
// given mass ratios, distances and coefficients, so a client can draw the
// paper's Figs. 14–16 without running a simulation.

#include "floatarm/core/spec_error.hpp"
#include "floatarm/core/update_schedule.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "request_body.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

core::NegativeShift negative_shift_from(const Json& value, const std::string& path) {
  const std::string text = codec::read_string(value, path);
  if (text == "stretch") return core::NegativeShift::Stretch;
  if (text == "shift_later") return core::NegativeShift::ShiftLater;
  throw core::SpecError(path, "must be \"stretch\" or \"shift_later\"");
}

Json sequence_json(double mass_ratio, double delta_e_percent, const core::HeuristicSequence& s) {
  return {{"mass_ratio", mass_ratio},
          {"delta_e_percent", delta_e_percent},
          {"t_u_base_percent", s.t_u_base_percent},  // eq 43
          {"k_t", s.k_t},                            // eq 44
          {"t_u_percent", s.t_u_percent},            // eq 45
          {"c_f_percent", s.c_f_percent},            // eq 47
          {"delta_k_percent", s.delta_k_percent},    // eq 48
          {"n_k", s.n_k},                            // eq 49
          {"shift_percent", s.shift_percent},        // eq 50
          {"reference_k_percent", s.reference_k_percent},  // Fig. 16's abscissa: k = T_u + i Δk
          {"unshifted_percent", s.unshifted_percent},      // eq 46 at each k
          {"times_percent", s.times_percent}};
}

Json heuristics_of(const Json& document, std::size_t max_points) {
  codec::ObjectReader reader(document, "");
  core::HeuristicCoefficients coefficients;
  if (const Json* c = reader.get("coefficients")) {
    coefficients = codec::with_prefix("coefficients", [&] { return codec::coefficients_from_json(*c); });
  }
  core::NegativeShift shift = core::NegativeShift::Stretch;
  if (const Json* n = reader.get("negative_shift")) shift = negative_shift_from(*n, "negative_shift");
  const Json& points = codec::read_array(reader.require("points"), "points");
  reader.finish();
  if (points.size() > max_points) {
    throw core::SpecError("points", "at most " + std::to_string(max_points) + " points per request");
  }
  Json out = Json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string path = codec::element_path("points", i);
    codec::ObjectReader point(points[i], path);
    const double mass_ratio = codec::read_number(point.require("mass_ratio"), point.path_of("mass_ratio"));
    const double delta_e =
        codec::read_number(point.require("delta_e_percent"), point.path_of("delta_e_percent"));
    point.finish();
    if (!(mass_ratio >= 0.0)) throw core::SpecError(point.path_of("mass_ratio"), "must be >= 0");
    if (!(delta_e >= 0.0 && delta_e <= 200.0)) {
      throw core::SpecError(point.path_of("delta_e_percent"), "must be within [0, 200] percent");
    }
    out.push_back(sequence_json(mass_ratio, delta_e, core::heuristic_sequence(mass_ratio, delta_e, coefficients, shift)));
  }
  return {{"coefficients", codec::coefficients_to_json(coefficients)}, {"points", std::move(out)}};
}

}  // namespace

Json Service::heuristics(std::string_view body) const {
  return decode_body(body, [&](const Json& document) { return heuristics_of(document, limits_.max_heuristic_points); });
}

}  // namespace floatarm::server::service
