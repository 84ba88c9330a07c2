#pragma once
// JSON text <-> Json values. Strict parsing: malformed text is reported with
// its byte position; a number that overflows a double (1e400: JSON has no
// Infinity) and a member that appears twice in one object (JSON parsers differ
// on which copy wins, so neither is taken) are SpecErrors naming their path.
// Nesting deeper than 128 levels is refused before anything is built, so no
// input can exhaust the stack; ParseLimits bound what a document may hold.

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/parse_error.hpp"

namespace floatarm::server::codec {

// What a document may hold, checked while it is parsed: the value over a
// limit stops the parse, so no document over them is ever built whole (a
// request body's peak memory is bounded by these, not by its size).
struct ParseLimits {
  // An array that may hold at most `max_elements` elements. `path` is where
  // it stands with "[]" for any index ("axes.fields[].values"); the refusal is
  // SpecError(<the array's path as written>, message, kind).
  struct Array {
    std::string path;
    std::size_t max_elements = 0;
    std::string message;
    core::SpecError::Kind kind = core::SpecError::Kind::OverLimit;
  };

  // An array or an object costs about four numbers' memory (its slot and its
  // own vector or map), so it counts as that many values.
  static constexpr std::size_t kContainerWeight = 4;
  // Values of every kind (numbers, strings, booleans, nulls; arrays and
  // objects by their weight) in the document; over it:
  // SpecError("", "holds more than N values ...", OverLimit).
  std::size_t max_values = std::numeric_limits<std::size_t>::max();
  std::vector<Array> arrays;
};

// The limits of a request body whose lists are at most `max_entries` long
// (a sweep's max_points): room for that many entries of up to 12 values (a
// target [x, y, z] is 7, a fixed schedule 8) beside the rest of the document
// (2^16 values: a scenario of a hundred links is a few thousand).
ParseLimits request_limits(std::size_t max_entries);

// Throws ParseError for malformed text and core::SpecError for a duplicate
// member, a number beyond a double's range (1e400, naming its field) or a
// value over `limits`.
Json parse_json(std::string_view text, const ParseLimits& limits = {});

// Indented text (2 spaces) with a final newline; arrays of numbers on one
// line; doubles in their shortest exact form, non-finite numbers as null.
std::string format_json(const Json& value);

}  // namespace floatarm::server::codec
