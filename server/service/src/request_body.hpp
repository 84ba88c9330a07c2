#pragma once
// A request body read with the codec (the CLI's): text that is not JSON is
// Malformed, a refused value is Invalid, or TooLarge when it is over a limit
// the request set itself (a sweep's max_points), with the codec's field path.

#include <string>
#include <string_view>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/parse_error.hpp"
#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::service {

// Runs `decode` (text -> struct) on the body, turning the codec's errors into
// ServiceErrors.
template <class Decode>
auto decode_body(std::string_view body, Decode&& decode) {
  try {
    return decode(body);
  } catch (const codec::ParseError& e) {
    throw ServiceError(ErrorKind::Malformed, "the body is not JSON: line " + std::to_string(e.line()) +
                                                 ", column " + std::to_string(e.column()) + ": " +
                                                 e.detail());
  } catch (const core::SpecError& e) {
    const ErrorKind kind =
        e.kind() == core::SpecError::Kind::OverLimit ? ErrorKind::TooLarge : ErrorKind::Invalid;
    // An error about the document itself (not an object) has no field path.
    throw ServiceError(kind, e.field().empty() ? "the body " + e.message() : e.what(), e.field());
  }
}

}  // namespace floatarm::server::service
