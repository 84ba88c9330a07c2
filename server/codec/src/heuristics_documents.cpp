// POST /api/v1/heuristics's request and answer (heuristics_documents.hpp).
#include "floatarm/server/codec/heuristics_documents.hpp"

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

Json sequence_json(const HeuristicsPoint& point, const core::HeuristicSequence& s) {
  return {{"mass_ratio", point.mass_ratio},
          {"delta_e_percent", point.delta_e_percent},
          {"t_u_base_percent", s.t_u_base_percent},        // eq 43
          {"k_t", s.k_t},                                  // eq 44
          {"t_u_percent", s.t_u_percent},                  // eq 45
          {"c_f_percent", s.c_f_percent},                  // eq 47
          {"delta_k_percent", s.delta_k_percent},          // eq 48
          {"n_k", s.n_k},                                  // eq 49
          {"shift_percent", s.shift_percent},              // eq 50
          {"reference_k_percent", s.reference_k_percent},  // Fig. 16's abscissa: k = T_u + i Δk
          {"unshifted_percent", s.unshifted_percent},      // eq 46 at each k
          {"times_percent", s.times_percent}};
}

HeuristicsPoint point_from_json(const Json& value, const std::string& path) {
  ObjectReader point(value, path);
  HeuristicsPoint out;
  out.mass_ratio = read_number(point.require("mass_ratio"), point.path_of("mass_ratio"));
  out.delta_e_percent =
      read_number(point.require("delta_e_percent"), point.path_of("delta_e_percent"));
  point.finish();
  if (!(out.mass_ratio >= 0.0)) throw core::SpecError(point.path_of("mass_ratio"), "must be >= 0");
  if (!(out.delta_e_percent >= 0.0 && out.delta_e_percent <= 200.0)) {
    throw core::SpecError(point.path_of("delta_e_percent"), "must be within [0, 200] percent");
  }
  return out;
}

}  // namespace

HeuristicsRequest decode_heuristics_request(std::string_view text, std::size_t max_points) {
  // Counted while parsing: neither the document nor the work it asks for
  // grows past max_points points.
  ParseLimits limits = request_limits(max_points);
  limits.arrays.push_back({"points", max_points,
                           "at most " + std::to_string(max_points) + " points per request",
                           core::SpecError::Kind::Invalid});
  const Json document = parse_json(text, limits);
  ObjectReader reader(document, "");
  HeuristicsRequest request;
  if (const Json* c = reader.get("coefficients")) {
    request.coefficients = with_prefix("coefficients", [&] { return coefficients_from_json(*c); });
  }
  if (const Json* n = reader.get("negative_shift")) {
    request.negative_shift = negative_shift_from_json(*n, "negative_shift");
  }
  const Json& points = read_array(reader.require("points"), "points");
  reader.finish();
  for (std::size_t i = 0; i < points.size(); ++i) {
    request.points.push_back(point_from_json(points[i], element_path("points", i)));
  }
  return request;
}

std::string encode_heuristics(const HeuristicsAnswer& answer) {
  Json points = Json::array();
  for (std::size_t i = 0; i < answer.points.size() && i < answer.sequences.size(); ++i) {
    points.push_back(sequence_json(answer.points[i], answer.sequences[i]));
  }
  return Json({{"coefficients", coefficients_to_json(answer.coefficients)},
               {"points", std::move(points)}})
      .dump();
}

}  // namespace floatarm::server::codec
