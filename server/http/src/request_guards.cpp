#include "request_guards.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace floatarm::server::http {
namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// The host of a Host header value or an authority: "[::1]:8080" -> "::1",
// "name:8080" -> "name".
std::string host_part(const std::string& authority) {
  if (authority.starts_with('[')) {
    const std::size_t close = authority.find(']');
    return close == std::string::npos ? authority : authority.substr(1, close - 1);
  }
  const std::size_t colon = authority.find(':');
  return lowercase(colon == std::string::npos ? authority : authority.substr(0, colon));
}

bool is_ip_literal(const std::string& host) {
  unsigned char address[16];
  return inet_pton(AF_INET, host.c_str(), address) == 1 || inet_pton(AF_INET6, host.c_str(), address) == 1;
}

// IP literals cannot be rebound (DNS rebinding needs a name the attacker's
// DNS server answers for); localhost is resolved by the browser itself
// (RFC 6761 §6.3); a name without a dot ("x", a machine's own name) is
// resolved on this network, not by a public DNS server, so no remote page
// can rebind it either.
bool host_allowed(const std::string& host, const HttpOptions& options) {
  if (is_ip_literal(host) || host == "localhost" || host.ends_with(".localhost")) return true;
  if (!host.empty() && host.find('.') == std::string::npos) return true;
  return std::any_of(options.allowed_hosts.begin(), options.allowed_hosts.end(),
                     [&](const std::string& allowed) { return host_part(allowed) == host; });
}

bool has_control_byte(const std::string& text) {
  return std::any_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

bool is_mutation(const std::string& method) { return method != "GET" && method != "HEAD" && method != "OPTIONS"; }

// "http://host:port" names the same origin as the request when its authority
// is the request's Host.
bool same_origin(const std::string& origin, const std::string& host_header) {
  const std::string prefix = "http://";
  return lowercase(origin).starts_with(prefix) && lowercase(origin.substr(prefix.size())) == lowercase(host_header);
}

std::optional<Refusal> refuse_without_token(const httplib::Request& request, const HttpOptions& options) {
  // Reads and the pure computation of /heuristics stay open.
  if (options.token.empty() || !is_mutation(request.method) || request.path == "/api/v1/heuristics") return std::nullopt;
  const std::string header = request.get_header_value("Authorization");
  const std::size_t space = header.find(' ');
  if (space != std::string::npos && lowercase(header.substr(0, space)) == "bearer") {
    const std::size_t token_start = header.find_first_not_of(' ', space);
    const std::string given = token_start == std::string::npos ? "" : header.substr(token_start);
    // Constant time in the token's bytes, so it cannot be guessed byte by byte from timings.
    unsigned char difference = given.size() == options.token.size() ? 0 : 1;
    for (std::size_t i = 0; i < given.size(); ++i) {
      difference |= static_cast<unsigned char>(given[i] ^ options.token[i % options.token.size()]);
    }
    if (difference == 0) return std::nullopt;
  }
  return Refusal{401, "a bearer token is required for this request (Authorization: Bearer <token>)", "Authorization"};
}

}  // namespace

std::optional<Refusal> refuse_hostile_request(const httplib::Request& request, const HttpOptions& options) {
  if (has_control_byte(request.path)) {
    return Refusal{400, "the path has a control byte (such as %00): no such resource can exist", "path"};
  }
  if (request.has_header("Host")) {
    const std::string host = host_part(request.get_header_value("Host"));
    if (!host_allowed(host, options)) {
      return Refusal{403,
                     "Host \"" + host + "\" is not a name this server answers to (a guard against DNS rebinding): " +
                         "start it with --allowed-host " + host + " to allow it",
                     "Host"};
    }
  }
  if (is_mutation(request.method) && request.has_header("Origin")) {
    const std::string origin = request.get_header_value("Origin");
    if (origin != options.cors_origin && !same_origin(origin, request.get_header_value("Host"))) {
      return Refusal{403,
                     "a " + request.method + " from the web page at " + origin +
                         " is refused (another origin): start the server with --cors-origin " + origin +
                         " to allow it",
                     "Origin"};
    }
  }
  return refuse_without_token(request, options);
}

}  // namespace floatarm::server::http
