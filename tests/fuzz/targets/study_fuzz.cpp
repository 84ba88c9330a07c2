// codec::decode_study_submission (a study's body, POST /api/v1/studies, and
// `floatarm study`'s file) and codec::decode_study (the stored form).
// Property: refusals are ParseError or SpecError only, the stored form of an
// accepted study decodes, and encoding it again gives the same document.
#include "floatarm/server/codec/study_documents.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

// The server's default --max-sweep-points: lists over it are refused while parsing.
constexpr std::uint64_t kMaxPoints = 100'000;

floatarm::study::StudySpec decode_submission(std::string_view text) {
  return codec::decode_study_submission(text, kMaxPoints);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(
      floatarm::fuzz::as_text(data, size), decode_submission,
      codec::encode_study, codec::decode_study);
  return 0;
}
