#pragma once
// Domain errors to HTTP: the one place a ServiceError kind becomes a status.
// Every error body is codec::error_document: {"error": <message>, "field": <path> | null}.

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {

int http_status(service::ErrorKind kind);

}  // namespace floatarm::server::http
