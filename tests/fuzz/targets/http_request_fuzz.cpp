// Bytes as a client sends them on one connection, through what `floatarm
// serve` does with them (server/http/src/connection_front.cpp): framed into
// requests by http::frame_request, each whole request parsed and routed by
// httplib on a buffered stream (HttplibRouter), past the real request guards
// (Host, Origin, token, control bytes) and the strict query parser.
// Properties: the framing is consistent (a complete request ends inside the
// bytes, after its head; a refusal is one of the documented statuses); every
// complete request gets exactly one response, a well-formed status line that
// is never a 5xx.
#include <string>
#include <string_view>

// First: it includes the service's headers (Eigen) before httplib.h, whose
// <resolv.h> defines a `_res` macro that breaks Eigen's.
#include "request_guards.hpp"

#include "buffered_stream.hpp"
#include "floatarm/server/http/query.hpp"
#include "floatarm/server/http/request_framing.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "fuzz_support.hpp"
#include "httplib_router.hpp"

namespace http = floatarm::server::http;

namespace {

http::HttpOptions guard_options() {
  http::HttpOptions options;
  options.token = "fuzz-token";
  options.allowed_hosts = {"lab.example"};
  options.cors_origin = "http://app.example";
  return options;
}

// A route that reads every kind of query parameter, as the API's list and
// results routes do; errors become the API's 4xx.
void query_route(const httplib::Request& request, httplib::Response& response) {
  try {
    http::check_query_names(request, {"state", "limit", "offset", "mass_ratio", "schedule", "format"});
    http::query_state(request);
    http::query_page(request);
    http::query_number(request, "mass_ratio");
    http::query_integer(request, "schedule");
    http::wants_csv(request);
    response.status = 200;
  } catch (const floatarm::server::service::ServiceError&) {
    response.status = 400;
  }
}

http::HttplibRouter& router() {
  static http::HttplibRouter* instance = [] {
    auto* r = new http::HttplibRouter;
    static const http::HttpOptions options = guard_options();
    r->set_pre_routing_handler([](const httplib::Request& request, httplib::Response& response) {
      if (const auto refused = http::refuse_hostile_request(request, options)) {
        response.status = refused->status;
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    r->Get("/q", query_route);
    r->Post("/p", [](const httplib::Request& request, httplib::Response& response) {
      response.set_content(std::to_string(request.body.size()), "text/plain");
    });
    return r;
  }();
  return *instance;
}

int status_of(std::string_view response) {
  if (!response.starts_with("HTTP/1.1 ") || response.size() < 12) {
    floatarm::fuzz::finding("a response without a status line", response.substr(0, 64));
  }
  const std::string_view code = response.substr(9, 3);
  int status = 0;
  for (const char c : code) {
    if (c < '0' || c > '9') floatarm::fuzz::finding("a status that is not three digits", response.substr(0, 64));
    status = status * 10 + (c - '0');
  }
  return status;
}

bool is_documented_refusal(int status) {
  switch (status) {
    case 400: case 411: case 413: case 414: case 431: case 501: case 505: return true;
    default: return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes = floatarm::fuzz::as_text(data, size);
  http::FramingLimits limits;
  limits.max_body_bytes = 1 << 16;
  const http::Peer peer{"127.0.0.1", 40000, "127.0.0.1", 8080};
  while (!bytes.empty()) {
    const http::Framing framing = http::frame_request(bytes, limits);
    if (framing.status == http::Framing::Status::Refused) {
      if (!is_documented_refusal(framing.refusal_status) || framing.refusal.empty()) {
        floatarm::fuzz::finding("an undocumented refusal", std::to_string(framing.refusal_status));
      }
      return 0;
    }
    if (framing.status == http::Framing::Status::Incomplete) {
      if (framing.complete_at_bytes != 0 && framing.complete_at_bytes <= bytes.size()) {
        floatarm::fuzz::finding("incomplete although its known end has arrived", std::to_string(framing.complete_at_bytes));
      }
      return 0;
    }
    if (framing.request_bytes == 0 || framing.request_bytes > bytes.size() || framing.head_bytes > framing.request_bytes) {
      floatarm::fuzz::finding("a complete request that does not end inside the bytes", std::to_string(framing.request_bytes));
    }
    const http::HandledRequest handled = router().handle(bytes.substr(0, framing.request_bytes), peer, false);
    const int status = status_of(handled.response);
    if (status >= 500) floatarm::fuzz::finding("a 5xx answer", handled.response.substr(0, 200));
    if (handled.close) return 0;
    bytes.remove_prefix(framing.request_bytes);
  }
  return 0;
}
