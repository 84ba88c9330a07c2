#pragma once
// Domain errors to HTTP: the one place a ServiceError kind becomes a status.
// Every error body is {"error": <message>, "field": <path> | null}.

#include <string>

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {

int http_status(service::ErrorKind kind);
std::string error_body(const std::string& message, const std::string& field);

}  // namespace floatarm::server::http
