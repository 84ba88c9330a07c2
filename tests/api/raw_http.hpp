#pragma once
// HTTP/1.1 over a plain TCP socket, byte for byte, for the tests a client
// library cannot express: pipelined requests, conflicting framing headers,
// slow or never-finished requests, forged Host and Origin headers, and
// whether the server closed the connection after its reply. Header-only, so
// bench/abuse_bench.cpp uses it too.
//
// Every wait is bounded by a timeout given by the caller: a server that never
// answers or never closes makes a test fail, not hang.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server_process.hpp"

namespace floatarm::apitest {

// Raises this process's RLIMIT_NOFILE soft limit to its hard limit (a child
// started afterwards, such as the server, inherits it); returns the new soft
// limit.
inline rlim_t raise_open_file_limit() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0;
  if (limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &limit);
    ::getrlimit(RLIMIT_NOFILE, &limit);
  }
  return limit.rlim_cur;
}

inline std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// One response as it came off the wire.
struct RawResponse {
  int status = 0;
  std::string reason;
  std::vector<std::pair<std::string, std::string>> headers;  // names as sent
  std::string body;

  std::string header(const std::string& name) const {
    const std::string wanted = lowercase(name);
    for (const auto& [key, value] : headers) {
      if (lowercase(key) == wanted) return value;
    }
    return {};
  }
  // As the fixture's Reply, so is_error() and describe() apply.
  Reply reply() const {
    Reply r;
    r.status = status;
    r.body = body;
    for (const auto& [key, value] : headers) r.headers.emplace(key, value);
    if (status == 0) r.transport_error = "no response";
    return r;
  }
};

// What read_response() saw: a response, or why there is none.
struct RawRead {
  std::optional<RawResponse> response;
  bool closed = false;     // EOF or reset before a whole response
  bool timed_out = false;  // nothing complete within the timeout
  std::string error;       // a description when there is no response

  std::string describe() const {
    if (response) return response->reply().describe();
    return error;
  }
};

// A client connection to 127.0.0.1:port. Blocking sends (small, loopback),
// reads bounded by poll().
class RawConnection {
 public:
  RawConnection() = default;
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  RawConnection(RawConnection&& other) noexcept
      : fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)), eof_(other.eof_) {}
  RawConnection& operator=(RawConnection&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = std::exchange(other.fd_, -1);
      buffer_ = std::move(other.buffer_);
      eof_ = other.eof_;
    }
    return *this;
  }
  ~RawConnection() { close(); }

  // Connects within `timeout`; false (with errno's text in `error`) when it cannot.
  bool connect(int port, std::chrono::milliseconds timeout = 5000ms, std::string* error = nullptr,
               const char* address = "127.0.0.1") {
    close();
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) return fail(error, "socket");
    const int yes = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, address, &to.sin_addr);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
      if (errno != EINPROGRESS) return fail(error, "connect");
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
        errno = ETIMEDOUT;
        return fail(error, "connect");
      }
      int so_error = 0;
      socklen_t length = sizeof so_error;
      ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &so_error, &length);
      if (so_error != 0) {
        errno = so_error;
        return fail(error, "connect");
      }
    }
    // Blocking from here on; reads are bounded by poll().
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
    buffer_.clear();
    eof_ = false;
    return true;
  }

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  // Sends every byte; false when the connection refused them (closed or reset).
  bool send(const std::string& bytes) {
    std::size_t sent = 0;
    while (fd_ >= 0 && sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return fd_ >= 0;
  }

  // Reads one whole response (Content-Length, chunked, or until close when
  // it has neither) within `timeout`. Bytes after it stay buffered for the
  // next call, so pipelined replies are read one by one.
  RawRead read_response(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    RawRead result;
    while (true) {
      std::size_t consumed = 0;
      if (auto parsed = parse(consumed)) {
        buffer_.erase(0, consumed);
        result.response = std::move(parsed);
        return result;
      }
      if (!parse_error_.empty()) {
        result.error = "unreadable response: " + parse_error_ + "; bytes: " + buffer_.substr(0, 300);
        return result;
      }
      if (eof_) {
        result.closed = true;
        result.error = buffer_.empty() ? "the connection closed without a response"
                                       : "the connection closed within a response: " +
                                             buffer_.substr(0, 300);
        return result;
      }
      if (!fill(deadline)) {
        if (!eof_) {
          result.timed_out = true;
          result.error = "no whole response within " + std::to_string(timeout.count()) + " ms" +
                         (buffer_.empty() ? std::string() : "; got: " + buffer_.substr(0, 300));
          return result;
        }
      }
    }
  }

  // Waits up to `timeout` for the peer to close (EOF or reset), discarding
  // anything else it sends; true when it closed.
  bool closed_within(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!eof_) {
      if (!fill(deadline) && !eof_) return false;
    }
    return true;
  }

  // Whether the peer has closed by now (a non-blocking look).
  bool peer_closed() { return closed_within(0ms); }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  const std::string& buffered() const { return buffer_; }

 private:
  static bool fail(std::string* error, const char* what) {
    if (error) *error = std::string(what) + ": " + std::strerror(errno);
    return false;
  }

  // Reads what is available before `deadline` into the buffer; false when
  // nothing came (timeout, or EOF: then eof_ is set).
  bool fill(Clock::time_point deadline) {
    if (fd_ < 0) {
      eof_ = true;
      return false;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::max<long long>(0, left.count())));
    if (ready <= 0) return false;
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      return true;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
    eof_ = true;  // 0: EOF; ECONNRESET and the like: reset
    return false;
  }

  // One response from the front of the buffer, or nothing yet (parse_error_
  // set when the bytes cannot be a response).
  std::optional<RawResponse> parse(std::size_t& consumed) {
    parse_error_.clear();
    const std::size_t head_end = buffer_.find("\r\n\r\n");
    if (head_end == std::string::npos) return std::nullopt;
    RawResponse response;
    std::size_t line_end = buffer_.find("\r\n");
    const std::string status_line = buffer_.substr(0, line_end);
    if (!status_line.starts_with("HTTP/1.") || status_line.size() < 12) {
      parse_error_ = "bad status line \"" + status_line + "\"";
      return std::nullopt;
    }
    response.status = std::atoi(status_line.c_str() + 9);
    response.reason = status_line.size() > 13 ? status_line.substr(13) : std::string();
    std::size_t at = line_end + 2;
    while (at < head_end + 2) {
      const std::size_t end = buffer_.find("\r\n", at);
      const std::string line = buffer_.substr(at, end - at);
      at = end + 2;
      if (line.empty()) break;
      const std::size_t colon = line.find(':');
      if (colon == std::string::npos) {
        parse_error_ = "bad header line \"" + line + "\"";
        return std::nullopt;
      }
      std::string value = line.substr(colon + 1);
      while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.erase(0, 1);
      while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.pop_back();
      response.headers.emplace_back(line.substr(0, colon), value);
    }
    std::size_t body_start = head_end + 4;
    if (lowercase(response.header("Transfer-Encoding")).find("chunked") != std::string::npos) {
      std::size_t pos = body_start;
      while (true) {
        const std::size_t size_end = buffer_.find("\r\n", pos);
        if (size_end == std::string::npos) return std::nullopt;
        const std::size_t size = std::strtoull(buffer_.c_str() + pos, nullptr, 16);
        pos = size_end + 2;
        if (size == 0) {  // trailers, then an empty line
          const std::size_t trailer_end = buffer_.find("\r\n", pos);
          if (trailer_end == std::string::npos) return std::nullopt;
          if (trailer_end == pos) {
            consumed = pos + 2;
            return response;
          }
          const std::size_t all_end = buffer_.find("\r\n\r\n", pos);
          if (all_end == std::string::npos) return std::nullopt;
          consumed = all_end + 4;
          return response;
        }
        if (buffer_.size() < pos + size + 2) return std::nullopt;
        response.body.append(buffer_, pos, size);
        pos += size + 2;
      }
    }
    const std::string length = response.header("Content-Length");
    // (No HEAD requests here: their responses would be bodiless too.)
    const bool bodiless = response.status / 100 == 1 || response.status == 204 || response.status == 304;
    if (!length.empty() || bodiless) {
      const std::size_t size = bodiless ? 0 : std::strtoull(length.c_str(), nullptr, 10);
      if (buffer_.size() < body_start + size) return std::nullopt;
      response.body = buffer_.substr(body_start, size);
      consumed = body_start + size;
      return response;
    }
    // Neither: the body runs until the connection closes.
    if (!eof_) return std::nullopt;
    response.body = buffer_.substr(body_start);
    consumed = buffer_.size();
    return response;
  }

  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
  std::string parse_error_;
};

// "GET /api/v1/health HTTP/1.1\r\nHost: ...\r\n<extra>\r\n" and so on: a request
// head with the given header lines (each without its CRLF).
inline std::string request_head(const std::string& method, const std::string& target,
                                const std::vector<std::string>& header_lines) {
  std::string head = method + " " + target + " HTTP/1.1\r\n";
  for (const std::string& line : header_lines) head += line + "\r\n";
  return head + "\r\n";
}

// One request on a fresh connection and its response (status 0 when there was none).
inline RawResponse exchange(int port, const std::string& bytes,
                            std::chrono::milliseconds timeout = 10000ms, RawRead* read = nullptr) {
  RawConnection connection;
  std::string error;
  RawRead got;
  if (!connection.connect(port, 5000ms, &error)) {
    got.error = error;
  } else {
    connection.send(bytes);
    got = connection.read_response(timeout);
  }
  if (read) *read = got;
  return got.response.value_or(RawResponse{});
}

// The value of a percentile p in [0, 1] of `values` (linear between ranks).
inline double percentile_of(std::vector<double> values, double p) {
  if (values.empty()) return -1.0;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(h);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace floatarm::apitest
