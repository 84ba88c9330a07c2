#pragma once
// JSON text <-> Json values. Strict parsing: malformed text and numbers that overflow a
// double are reported with their byte position; a member that appears twice in
// one object is a SpecError naming its path (JSON parsers differ on which copy
// wins, so neither is taken). Nesting deeper than 128 levels is refused
// before anything is built, so no input can exhaust memory or the stack.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

class ParseError : public std::invalid_argument {
 public:
  // `byte` is 1-based (the offending character), line and column too.
  ParseError(std::size_t byte, std::size_t line, std::size_t column, const std::string& detail);

  std::size_t byte() const { return byte_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& detail() const { return detail_; }

 private:
  std::size_t byte_;
  std::size_t line_;
  std::size_t column_;
  std::string detail_;
};

// Throws ParseError for malformed text and core::SpecError for a duplicate member.
Json parse_json(std::string_view text);

// Indented text (2 spaces) with a final newline; arrays of numbers on one
// line; doubles in their shortest exact form, non-finite numbers as null.
std::string format_json(const Json& value);

}  // namespace floatarm::server::codec
