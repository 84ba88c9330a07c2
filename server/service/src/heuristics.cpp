// POST /api/v1/heuristics: the §9.1 heuristic's quantities (eqs 43–50) for
// given mass ratios, distances and coefficients, so a client can draw the
// paper's Figs. 14–16 without running a simulation.

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/server/service/service.hpp"
#include "request_body.hpp"

namespace floatarm::server::service {

codec::HeuristicsAnswer Service::heuristics(std::string_view body) const {
  const codec::HeuristicsRequest request = decode_body(body, [&](std::string_view text) {
    return codec::decode_heuristics_request(text, limits_.max_heuristic_points);
  });
  codec::HeuristicsAnswer answer;
  answer.coefficients = request.coefficients;
  answer.points = request.points;
  for (const codec::HeuristicsPoint& p : request.points) {
    answer.sequences.push_back(core::heuristic_sequence(p.mass_ratio, p.delta_e_percent,
                                                        request.coefficients,
                                                        request.negative_shift));
  }
  return answer;
}

}  // namespace floatarm::server::service
