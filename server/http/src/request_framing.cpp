#include "floatarm/server/http/request_framing.hpp"

#include <optional>

namespace floatarm::server::http {
namespace {

constexpr std::size_t kMaxChunkSizeLineBytes = 64;  // 16 hex digits and CRLF, with room

// RFC 9110 §5.6.2: tchar.
bool is_token_char(char c) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  switch (c) {
    case '!': case '#': case '$': case '%': case '&': case '\'': case '*': case '+':
    case '-': case '.': case '^': case '_': case '`': case '|': case '~': return true;
    default: return false;
  }
}

bool is_token(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (!is_token_char(c)) return false;
  }
  return true;
}

bool same_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// RFC 9110 §5.6.3: optional whitespace around a field value.
std::string_view trim_whitespace(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

Framing refused(int status, std::string message, std::string field = "") {
  Framing framing;
  framing.status = Framing::Status::Refused;
  framing.refusal_status = status;
  framing.refusal = std::move(message);
  framing.refusal_field = std::move(field);
  return framing;
}

// 1*DIGIT (RFC 9110 §8.6): no sign, no list, no spaces. nullopt when it is not
// one or does not fit in `limit`; `*too_large` tells the two apart.
std::optional<std::size_t> parse_length(std::string_view text, std::size_t limit, bool* too_large) {
  *too_large = false;
  if (text.empty()) return std::nullopt;
  std::size_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    if (value > (limit - static_cast<std::size_t>(c - '0')) / 10) {
      *too_large = true;
      return std::nullopt;
    }
    value = value * 10 + static_cast<std::size_t>(c - '0');
  }
  return value;
}

// The line that starts at `from`, without its CRLF; nullopt while its end has
// not arrived. `*bare_lf` is set when it ends in LF alone.
std::optional<std::string_view> line_at(std::string_view received, std::size_t from, std::size_t max_bytes,
                                        bool* bare_lf) {
  *bare_lf = false;
  const std::size_t end = received.find('\n', from);
  if (end == std::string_view::npos || end - from + 1 > max_bytes) return std::nullopt;
  if (end == from || received[end - 1] != '\r') {
    *bare_lf = true;
    return std::string_view();
  }
  return received.substr(from, end - 1 - from);
}

// request-line = method SP request-target SP HTTP-version (RFC 9112 §3).
std::optional<Framing> check_request_line(std::string_view line, std::string_view* method, bool* http_1_1) {
  const std::size_t first_space = line.find(' ');
  const std::size_t last_space = line.rfind(' ');
  if (first_space == std::string_view::npos || first_space == last_space) {
    return refused(400, "bad request line: expected METHOD TARGET HTTP/1.1");
  }
  *method = line.substr(0, first_space);
  const std::string_view target = line.substr(first_space + 1, last_space - first_space - 1);
  const std::string_view version = line.substr(last_space + 1);
  if (!is_token(*method)) return refused(400, "bad request line: the method is not a token");
  if (target.empty()) return refused(400, "bad request line: no request target");
  for (const char c : target) {
    // Visible ASCII only (RFC 3986): no spaces, controls or raw 8-bit bytes.
    if (static_cast<unsigned char>(c) <= 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      return refused(400, "bad request line: the target has a byte that must be percent-encoded");
    }
  }
  if (version == "HTTP/1.1") {
    *http_1_1 = true;
  } else if (version == "HTTP/1.0") {
    *http_1_1 = false;
  } else if (version.starts_with("HTTP/")) {
    return refused(505, "HTTP version not supported: use HTTP/1.1");
  } else {
    return refused(400, "bad request line: no HTTP version");
  }
  return std::nullopt;
}

// The body of a chunked request from `from` (RFC 9112 §7.1): chunk sizes in
// hex, each chunk followed by CRLF, a last chunk of size 0 and an empty line.
// Chunk extensions and trailers are refused, not skipped.
Framing frame_chunked_body(std::string_view received, std::size_t from, const FramingLimits& limits,
                           Framing framing) {
  std::size_t position = from;
  std::size_t body_bytes = 0;
  for (;;) {
    bool bare_lf = false;
    const std::optional<std::string_view> size_line = line_at(received, position, kMaxChunkSizeLineBytes, &bare_lf);
    if (!size_line) {
      if (received.size() - position > kMaxChunkSizeLineBytes) return refused(400, "bad chunked body: chunk size line too long");
      return framing;
    }
    if (bare_lf) return refused(400, "bad chunked body: a chunk size line must end with CRLF");
    if (size_line->empty() || size_line->size() > 16) return refused(400, "bad chunked body: bad chunk size");
    std::size_t chunk_bytes = 0;
    for (const char c : *size_line) {
      int digit = -1;
      if (c >= '0' && c <= '9') digit = c - '0';
      if (c >= 'a' && c <= 'f') digit = c - 'a' + 10;
      if (c >= 'A' && c <= 'F') digit = c - 'A' + 10;
      if (digit < 0) {
        return refused(400, c == ';' ? "bad chunked body: chunk extensions are not supported"
                                     : "bad chunked body: bad chunk size");
      }
      chunk_bytes = chunk_bytes * 16 + static_cast<std::size_t>(digit);
    }
    position += size_line->size() + 2;
    if (chunk_bytes > limits.max_body_bytes - body_bytes) {
      return refused(413, "the request body is larger than " + std::to_string(limits.max_body_bytes) + " bytes",
                     "Transfer-Encoding");
    }
    body_bytes += chunk_bytes;
    if (chunk_bytes == 0) {
      if (received.size() - position < 2) return framing;
      if (received.substr(position, 2) != "\r\n") return refused(400, "bad chunked body: trailers are not supported");
      framing.status = Framing::Status::Complete;
      framing.request_bytes = position + 2;
      framing.expects_continue = false;
      return framing;
    }
    if (received.size() - position < chunk_bytes + 2) return framing;
    if (received.substr(position + chunk_bytes, 2) != "\r\n") {
      return refused(400, "bad chunked body: a chunk must end with CRLF");
    }
    position += chunk_bytes + 2;
  }
}

}  // namespace

Framing frame_request(std::string_view received, const FramingLimits& limits) {
  Framing framing;
  bool bare_lf = false;
  const std::optional<std::string_view> request_line =
      line_at(received, 0, limits.max_request_line_bytes + 2, &bare_lf);
  if (!request_line) {
    if (received.size() > limits.max_request_line_bytes + 1) {
      return refused(414, "the request line is longer than " + std::to_string(limits.max_request_line_bytes) + " bytes");
    }
    return framing;
  }
  if (bare_lf) return refused(400, "bad request line: it must end with CRLF");
  std::string_view method;
  bool http_1_1 = true;
  if (auto refusal = check_request_line(*request_line, &method, &http_1_1)) return *refusal;

  std::size_t position = request_line->size() + 2;
  std::size_t header_count = 0;
  std::size_t host_headers = 0;
  std::optional<std::string_view> content_length;
  std::optional<std::string_view> transfer_encoding;
  bool expects_continue = false;
  for (;;) {
    const std::size_t room = limits.max_head_bytes > position ? limits.max_head_bytes - position : 0;
    const std::optional<std::string_view> line = line_at(received, position, room, &bare_lf);
    if (!line) {
      if (received.size() > limits.max_head_bytes) {
        return refused(431, "the request head is longer than " + std::to_string(limits.max_head_bytes) + " bytes");
      }
      return framing;
    }
    if (bare_lf) return refused(400, "bad header: every line of the head must end with CRLF");
    position += line->size() + 2;
    if (line->empty()) break;
    if (++header_count > limits.max_header_count) {
      return refused(431, "more than " + std::to_string(limits.max_header_count) + " headers");
    }
    if (line->front() == ' ' || line->front() == '\t') {
      return refused(400, "bad header: folded header lines are not accepted (RFC 9112 §5.2)");
    }
    const std::size_t colon = line->find(':');
    if (colon == std::string_view::npos || !is_token(line->substr(0, colon))) {
      return refused(400, "bad header: expected NAME: VALUE with no space before the colon");
    }
    const std::string_view name = line->substr(0, colon);
    const std::string_view value = trim_whitespace(line->substr(colon + 1));
    for (const char c : value) {
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f) {
        return refused(400, "bad header " + std::string(name) + ": a control character in its value");
      }
    }
    if (same_ignoring_case(name, "Content-Length")) {
      if (content_length) return refused(400, "two Content-Length headers (RFC 9112 §6.3)", "Content-Length");
      content_length = value;
    } else if (same_ignoring_case(name, "Transfer-Encoding")) {
      if (transfer_encoding) return refused(400, "two Transfer-Encoding headers", "Transfer-Encoding");
      transfer_encoding = value;
    } else if (same_ignoring_case(name, "Host")) {
      ++host_headers;
    } else if (same_ignoring_case(name, "Expect")) {
      expects_continue = same_ignoring_case(value, "100-continue");
    }
  }
  framing.head_bytes = position;
  if (http_1_1 && host_headers != 1) {
    return refused(400, host_headers == 0 ? "an HTTP/1.1 request needs a Host header (RFC 9112 §3.2)"
                                          : "two Host headers (RFC 9112 §3.2)",
                   "Host");
  }
  if (content_length && transfer_encoding) {
    return refused(400, "Content-Length and Transfer-Encoding together (RFC 9112 §6.3)", "Transfer-Encoding");
  }
  if (transfer_encoding) {
    if (!same_ignoring_case(*transfer_encoding, "chunked")) {
      return refused(501, "Transfer-Encoding \"" + std::string(*transfer_encoding) +
                              "\" is not supported: send Content-Length or Transfer-Encoding: chunked",
                     "Transfer-Encoding");
    }
    framing.expects_continue = expects_continue;
    return frame_chunked_body(received, position, limits, framing);
  }
  if (content_length) {
    bool too_large = false;
    const std::optional<std::size_t> body_bytes = parse_length(*content_length, limits.max_body_bytes, &too_large);
    if (too_large || (body_bytes && *body_bytes > limits.max_body_bytes)) {
      return refused(413, "the request body is larger than " + std::to_string(limits.max_body_bytes) + " bytes",
                     "Content-Length");
    }
    if (!body_bytes) {
      return refused(400, "Content-Length \"" + std::string(*content_length) + "\" is not one number (RFC 9112 §6.3)",
                     "Content-Length");
    }
    framing.complete_at_bytes = position + *body_bytes;
    if (received.size() >= framing.complete_at_bytes) {
      framing.status = Framing::Status::Complete;
      framing.request_bytes = framing.complete_at_bytes;
    } else {
      framing.expects_continue = expects_continue;
    }
    return framing;
  }
  if (method == "POST" || method == "PUT" || method == "PATCH") {
    return refused(411, "a " + std::string(method) +
                            " needs a Content-Length (0 for an empty body) or Transfer-Encoding: chunked",
                   "Content-Length");
  }
  framing.status = Framing::Status::Complete;
  framing.request_bytes = position;
  return framing;
}

}  // namespace floatarm::server::http
