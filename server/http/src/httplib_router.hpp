#pragma once
// httplib's request parsing, routing and response writing, run on one
// request the connection front has already read whole (process_request is
// protected in httplib::Server, hence the subclass). The routes are added as
// on any httplib::Server.

#include <httplib.h>

#include <string>
#include <string_view>

#include "buffered_stream.hpp"
#include "connection_front.hpp"

namespace floatarm::server::http {

class HttplibRouter final : public httplib::Server {
 public:
  HandledRequest handle(std::string_view request, const Peer& peer, bool close_requested) {
    HandledRequest handled;
    BufferedStream stream(request, peer, handled.response);
    bool connection_closed = false;
    process_request(stream, close_requested, connection_closed, {});
    const std::size_t head_end = handled.response.find("\r\n\r\n");
    handled.close = close_requested || connection_closed ||
                    handled.response.substr(0, head_end).find("\r\nConnection: close\r\n") != std::string::npos;
    return handled;
  }
};

}  // namespace floatarm::server::http
