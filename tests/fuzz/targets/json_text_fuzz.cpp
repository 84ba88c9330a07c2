// codec::parse_json, the strict parser under every decoder (depth limit,
// duplicate members, byte positions), and codec::format_json, the CLI's
// output. Property: refusals are ParseError or SpecError (a duplicate member)
// only, and the formatted text of a parsed document parses to a document
// that formats the same.
#include <string>
#include <string_view>

#include "floatarm/server/codec/json_text.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // With its default limits (ParseLimits{}), as every decoder but a submission's.
  const auto parse = [](std::string_view text) { return codec::parse_json(text); };
  floatarm::fuzz::check_round_trip(
      floatarm::fuzz::as_text(data, size), parse,
      [](const codec::Json& value) { return codec::format_json(value); }, parse, {});
  return 0;
}
