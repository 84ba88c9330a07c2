#pragma once
// A request body read with the CLI's codec: text that is not JSON is
// Malformed, a refused value is Invalid with the codec's field path.

#include <string_view>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::service {

inline codec::Json parse_body(std::string_view body) {
  try {
    return codec::parse_json(body);
  } catch (const codec::ParseError& e) {
    throw ServiceError(ErrorKind::Malformed, "the body is not JSON: line " + std::to_string(e.line()) +
                                                 ", column " + std::to_string(e.column()) + ": " + e.detail());
  } catch (const core::SpecError& e) {
    throw ServiceError(ErrorKind::Invalid, e.what(), e.field());
  }
}

// Runs `decode` on the parsed body; a SpecError becomes `kind_of(error)`.
template <class Decode, class KindOf>
auto decode_body(std::string_view body, Decode&& decode, KindOf&& kind_of) {
  const codec::Json document = parse_body(body);
  try {
    return decode(document);
  } catch (const core::SpecError& e) {
    // An error about the document itself (not an object) has no field path.
    throw ServiceError(kind_of(e), e.field().empty() ? "the body " + e.message() : e.what(), e.field());
  }
}

template <class Decode>
auto decode_body(std::string_view body, Decode&& decode) {
  return decode_body(body, decode, [](const core::SpecError&) { return ErrorKind::Invalid; });
}

}  // namespace floatarm::server::service
