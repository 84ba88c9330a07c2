#pragma once
// Domain errors to HTTP: the one place a ServiceError kind becomes a status.
// Every error body is codec::error_document: {"error": <message>, "field": <path> | null}.

#include <string>

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {

int http_status(service::ErrorKind kind);

// A whole HTTP/1.1 response that closes the connection: the connection
// front's own refusals (408, 413, 503, …), written before any route runs.
// `json_body` is an error document the codec wrote.
std::string refusal_response(int status, const std::string& json_body);

}  // namespace floatarm::server::http
