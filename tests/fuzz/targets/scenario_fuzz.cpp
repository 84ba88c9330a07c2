// codec::decode_scenario: a job's body (POST /api/v1/jobs) and a stored spec.
// Property: refusals are ParseError or SpecError only, and
// encode_scenario(decode_scenario(encode_scenario(s))) is encode_scenario(s).
#include "floatarm/server/codec/scenario_documents.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(
      floatarm::fuzz::as_text(data, size), codec::decode_scenario,
      codec::encode_scenario, codec::decode_scenario);
  return 0;
}
