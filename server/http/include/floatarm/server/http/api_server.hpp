#pragma once
// The HTTP front of `floatarm serve` (docs/api.md): cpp-httplib routes that
// only read the request, call the Service and write its JSON; the bearer
// token, the body-size limit, CORS and the static dashboard from one folder.

#include <cstddef>
#include <memory>
#include <string>

#include "floatarm/server/service/service.hpp"

namespace floatarm::server::http {

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                       // 0 = any free port
  std::string token;                     // "" = no token: POSTs are open
  std::string web_root;                  // "" = no static files
  std::string cors_origin;               // "" = no CORS headers
  std::size_t max_body_bytes = 8u << 20;  // larger bodies get 413
  unsigned http_threads = 64;            // connections served at once (keep-alive holds one)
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
