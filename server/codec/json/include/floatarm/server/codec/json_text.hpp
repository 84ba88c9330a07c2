#pragma once
// JSON text <-> Json values. Strict parsing: malformed text and numbers that overflow a
// double are reported with their byte position; a member that appears twice in
// one object is a SpecError naming its path (JSON parsers differ on which copy
// wins, so neither is taken). Nesting deeper than 128 levels is refused
// before anything is built, so no input can exhaust memory or the stack.

#include <string>
#include <string_view>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/parse_error.hpp"

namespace floatarm::server::codec {

// Throws ParseError for malformed text and core::SpecError for a duplicate member.
Json parse_json(std::string_view text);

// Indented text (2 spaces) with a final newline; arrays of numbers on one
// line; doubles in their shortest exact form, non-finite numbers as null.
std::string format_json(const Json& value);

}  // namespace floatarm::server::codec
