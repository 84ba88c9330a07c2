#include "floatarm/server/http/error_response.hpp"

namespace floatarm::server::http {

int http_status(service::ErrorKind kind) {
  using service::ErrorKind;
  switch (kind) {
    case ErrorKind::Malformed: return 400;
    case ErrorKind::NotFound: return 404;
    case ErrorKind::Conflict: return 409;
    case ErrorKind::TooLarge: return 413;
    case ErrorKind::Invalid: return 422;
    case ErrorKind::QueueFull: return 429;
    case ErrorKind::Unavailable: return 503;
  }
  return 500;
}

}  // namespace floatarm::server::http
