// codec::schedule_bound_document_from_json: the document of `floatarm bound`
// (docs/study.md, "How good can a schedule be"). Property: refusals are
// ParseError or SpecError only, and the spec written back
// (schedule_bound_spec_to_json) decodes to the same spec.
#include <string>
#include <string_view>

#include "floatarm/server/codec/json_schedule_bound.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

floatarm::study::ScheduleBoundSpec decode(std::string_view text) {
  return codec::schedule_bound_document_from_json(codec::parse_json(text)).bound;
}

std::string encode(const floatarm::study::ScheduleBoundSpec& spec) {
  return codec::schedule_bound_spec_to_json(spec).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(floatarm::fuzz::as_text(data, size), decode, encode, decode);
  return 0;
}
