#pragma once
// The HTTP front of `floatarm serve` (docs/api.md): an event loop holds the
// connections and reads whole requests under a deadline
// (connection_front.hpp); cpp-httplib parses and routes each one on a pool
// thread; the routes only read the request, call the Service and write its
// JSON. Also here: the Host and Origin checks (DNS rebinding, cross-site
// submissions), the bearer token, CORS and the static dashboard from one folder.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "floatarm/server/service/service.hpp"

namespace floatarm::server::http {

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                       // 0 = any free port
  std::string token;                     // "" = no token: POSTs are open
  std::string web_root;                  // "" = no static files
  std::string cors_origin;               // "" = no CORS headers
  std::size_t max_body_bytes = 8u << 20;  // larger bodies get 413
  // Requests handled at once. Connections cost no thread (a slow or idle one
  // holds only its buffer), so this is sized for the store and the CPU.
  unsigned http_threads = 64;
  double request_timeout_s = 10.0;             // first byte to last of one request; 408 after
  std::size_t max_connections_per_client = 1024;  // per remote address; the next gets 503
  // Host names (besides IP literals and localhost) this server answers to:
  // any other Host is refused with 403, so a page on a rebound DNS name
  // cannot read the API.
  std::vector<std::string> allowed_hosts;
  // Called on the front's thread every few seconds while no request arrives
  // (`floatarm serve` gives freed memory back to the kernel there).
  std::function<void()> when_idle;
};

class ApiServer {
 public:
  ApiServer(service::Service& service, HttpOptions options);
  ~ApiServer();
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;

  // Binds the socket and returns the port (the free one chosen for port 0).
  // Throws std::runtime_error when the address cannot be bound.
  int bind();
  void serve();  // blocks until stop()
  void stop();   // thread-safe, callable from any thread

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floatarm::server::http
