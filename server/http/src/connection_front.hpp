#pragma once
// The connections of `floatarm serve`: one event loop (epoll) accepts them,
// reads each request whole under a deadline for its head and body together,
// and only then hands it to a pool thread; it writes the response back
// without blocking. A slow or idle client therefore holds a buffer, never a
// thread: thousands of them cost the API nothing but memory, which is
// bounded too (docs/api.md, "Connections").
//
// Requests on one connection are answered one at a time, in order, so
// pipelined requests get their responses in the order sent (RFC 9112 §9.3.2).

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "buffered_stream.hpp"
#include "floatarm/server/http/request_framing.hpp"

namespace floatarm::server::http {

struct FrontOptions {
  FramingLimits framing;
  std::chrono::milliseconds request_timeout{10'000};   // first byte of a request to its last (408 after)
  std::chrono::milliseconds keep_alive_timeout{2'000};  // idle between requests (closed after)
  std::chrono::milliseconds write_timeout{10'000};      // a response not progressing this long is dropped
  std::size_t max_connections_per_client = 1024;       // per remote address; the next gets 503
  std::size_t max_connections = 0;                      // 0 = from the file descriptor limit
  std::size_t max_buffered_request_bytes = 0;           // all connections' unread requests; 0 = 64 × max body
  std::size_t max_requests_per_connection = 10'000;
  unsigned handler_threads = 8;
  // Called on the loop's thread every `idle_period` while no request is
  // being read or handled.
  std::function<void()> when_idle;
  std::chrono::milliseconds idle_period{3'000};
};

// What a handler made of one request: the response's bytes, and whether the
// connection closes after them.
struct HandledRequest {
  std::string response;
  bool close = false;
};

// Runs on a pool thread with one whole request (as framed) and its peer;
// `close_requested` is true when the front will close the connection after
// this response (the handler must say "Connection: close").
using RequestHandler =
    std::function<HandledRequest(std::string_view request, const Peer& peer, bool close_requested)>;

// Builds the front's own refusal (408, 413, 503, …): a whole response that
// closes the connection. `field` names the header at fault, or is "".
using RefusalWriter = std::function<std::string(int status, const std::string& message, const std::string& field)>;

class ConnectionFront {
 public:
  ConnectionFront(FrontOptions options, RequestHandler handler, RefusalWriter refusal);
  ~ConnectionFront();
  ConnectionFront(const ConnectionFront&) = delete;
  ConnectionFront& operator=(const ConnectionFront&) = delete;

  // Binds and listens; returns the port (the free one chosen for port 0).
  // Throws std::runtime_error when the address cannot be bound.
  int bind(const std::string& host, int port);
  // Serves until stop(): requests already being handled are answered first.
  void run();
  void stop();  // thread-safe, callable from any thread

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floatarm::server::http
