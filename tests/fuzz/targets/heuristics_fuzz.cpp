// codec::decode_heuristics_request (POST /api/v1/heuristics), then what the
// service does with a request: core::heuristic_sequence per point (eqs 43-50)
// and codec::encode_heuristics. Property: refusals are ParseError or
// SpecError only; the request written back as JSON (its coefficients, negative
// shift and points) decodes to the same request; an accepted request is
// answered or refused with a SpecError (the API's 422), nothing else.
#include <string>
#include <string_view>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/server/codec/heuristics_documents.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;
namespace core = floatarm::core;

namespace {

// Small: the service's limit is larger, but the work per point is the same.
constexpr std::size_t kMaxPoints = 16;

codec::HeuristicsRequest decode(std::string_view text) {
  return codec::decode_heuristics_request(text, kMaxPoints);
}

// The request as its document (the codec writes only answers).
std::string encode(const codec::HeuristicsRequest& request) {
  codec::Json points = codec::Json::array();
  for (const codec::HeuristicsPoint& p : request.points) {
    points.push_back({{"mass_ratio", p.mass_ratio}, {"delta_e_percent", p.delta_e_percent}});
  }
  const char* shift =
      request.negative_shift == core::NegativeShift::Stretch ? "stretch" : "shift_later";
  return codec::Json({{"coefficients", codec::coefficients_to_json(request.coefficients)},
                      {"negative_shift", shift},
                      {"points", std::move(points)}})
      .dump();
}

// Service::heuristics (server/service/src/heuristics.cpp) after the decode.
void answer(const codec::HeuristicsRequest& request) {
  codec::HeuristicsAnswer answer;
  answer.coefficients = request.coefficients;
  answer.points = request.points;
  for (const codec::HeuristicsPoint& p : request.points) {
    answer.sequences.push_back(core::heuristic_sequence(p.mass_ratio, p.delta_e_percent,
                                                        request.coefficients,
                                                        request.negative_shift));
  }
  codec::encode_heuristics(answer);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = floatarm::fuzz::as_text(data, size);
  floatarm::fuzz::check_round_trip(text, decode, encode, decode, {});
  if (const auto request = floatarm::fuzz::accepted([&] { return decode(text); })) {
    floatarm::fuzz::accepted([&] {
      answer(*request);
      return 0;
    });
  }
  return 0;
}
