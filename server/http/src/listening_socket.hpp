#pragma once
// The sockets of the connection front: the listening one, and the text of an
// address.

#include <sys/socket.h>

#include <cstddef>
#include <string>

namespace floatarm::server::http {

struct ListeningSocket {
  int fd = -1;  // non-blocking, close-on-exec
  int port = 0;  // the bound one (the free one chosen for port 0)
};

// Binds `host`:`port` (any address getaddrinfo gives) and listens with the
// system's largest backlog. Throws std::runtime_error naming the address.
ListeningSocket listen_on(const std::string& host, int port);

// "127.0.0.1" or "::1", and the port.
std::string socket_address_text(const sockaddr_storage& address, int* port);

// How many connections the file-descriptor limit leaves room for, keeping
// `kept_free` descriptors for the database, logs and workers.
std::size_t connections_the_descriptor_limit_allows(std::size_t kept_free);

}  // namespace floatarm::server::http
