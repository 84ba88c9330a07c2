// codec::decode_study_submission (a study's body, POST /api/v1/studies, and
// `floatarm study`'s file) and codec::decode_study (the stored form).
// Property: refusals are ParseError or SpecError only, the stored form of an
// accepted study decodes, and encoding it again gives the same document.
#include "floatarm/server/codec/study_documents.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(
      floatarm::fuzz::as_text(data, size), codec::decode_study_submission,
      codec::encode_study, codec::decode_study);
  return 0;
}
