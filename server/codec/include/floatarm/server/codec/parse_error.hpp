#pragma once
// Text that is not JSON at all, with where it stops being JSON. Every decoder
// of the codec throws this for malformed text and core::SpecError (naming
// the field) for a document it refuses.

#include <cstddef>
#include <stdexcept>
#include <string>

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

}  // namespace floatarm::server::codec
