// codec::decode_sweep_submission (a sweep's body, POST /api/v1/sweeps, and
// `floatarm sweep`'s file) and codec::decode_sweep (the stored form).
// Property: refusals are ParseError or SpecError only, the stored form of an
// accepted sweep decodes, and encoding it again gives the same document.
#include "floatarm/server/codec/sweep_documents.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

// The server's default --max-sweep-points: lists over it are refused while parsing.
constexpr std::uint64_t kMaxPoints = 100'000;

floatarm::study::SweepSpec decode_submission(std::string_view text) {
  return codec::decode_sweep_submission(text, kMaxPoints);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(
      floatarm::fuzz::as_text(data, size), decode_submission,
      codec::encode_sweep, codec::decode_sweep);
  return 0;
}
