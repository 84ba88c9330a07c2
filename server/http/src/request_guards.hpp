#pragma once
// The checks every request passes before its route (docs/api.md, "Security"):
// - no control byte in the decoded path (a "%00" would cut a file name);
// - a Host this server answers to: IP literals, localhost, names without a
//   dot, and the names given with --allowed-host. A page on another name that a rebound DNS entry
//   points here is refused, so it cannot read the API;
// - no cross-origin mutation: a POST whose Origin is neither this server nor
//   the --cors-origin is refused, so a page the user visits cannot submit;
// - the bearer token on mutations when one is set (the scheme's case is
//   free, RFC 9110 §11.1).

#include <optional>
#include <string>

// Before httplib.h: it brings <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include "floatarm/server/http/api_server.hpp"

#include <httplib.h>

namespace floatarm::server::http {

struct Refusal {
  int status = 0;
  std::string message;
  std::string field;  // the header or part of the request at fault
};

std::optional<Refusal> refuse_hostile_request(const httplib::Request& request, const HttpOptions& options);

}  // namespace floatarm::server::http
