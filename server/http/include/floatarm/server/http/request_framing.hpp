#pragma once
// Where one HTTP/1.1 request ends in the bytes a connection has sent
// (RFC 9112 §2–§7). The front reads whole requests before a pool thread sees
// them (connection_front.hpp), so it finds their end itself, and it refuses
// every head whose framing two parsers could read two ways (the shapes of
// request smuggling): a second Content-Length, Content-Length beside
// Transfer-Encoding, a line not ended by CRLF, whitespace before a colon.
// Pure: no I/O, no allocation beyond the result; fuzzed (tests/fuzz).

#include <cstddef>
#include <string>
#include <string_view>

namespace floatarm::server::http {

struct FramingLimits {
  std::size_t max_request_line_bytes = 8192;  // longer: 414
  std::size_t max_head_bytes = 16384;         // request line and headers; longer: 431
  std::size_t max_header_count = 100;         // more: 431
  std::size_t max_body_bytes = 8u << 20;      // Content-Length or chunked total; larger: 413
};

struct Framing {
  enum class Status {
    Incomplete,  // more bytes are needed
    Complete,    // the first `request_bytes` bytes are one whole request
    Refused,     // answer `refusal_status` with `refusal` and close the connection
  };
  Status status = Status::Incomplete;
  std::size_t head_bytes = 0;     // once the head is complete (through its empty line)
  std::size_t request_bytes = 0;  // Complete: head and body
  // Incomplete with a complete head whose Content-Length is known: the
  // request is complete at this many bytes (0 = not known, e.g. chunked).
  std::size_t complete_at_bytes = 0;
  bool expects_continue = false;  // head complete, body not, and "Expect: 100-continue"
  int refusal_status = 0;
  std::string refusal;
  std::string refusal_field;  // the header at fault ("Content-Length", "Host", …), or ""
};

// `received` starts at the first byte of a request (empty lines before it are
// the caller's to drop, RFC 9112 §2.2).
Framing frame_request(std::string_view received, const FramingLimits& limits);

}  // namespace floatarm::server::http
