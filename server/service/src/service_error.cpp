#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::service {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Malformed: return "malformed";
    case ErrorKind::Invalid: return "invalid";
    case ErrorKind::NotFound: return "not_found";
    case ErrorKind::Conflict: return "conflict";
    case ErrorKind::TooLarge: return "too_large";
    case ErrorKind::QueueFull: return "queue_full";
    case ErrorKind::Unavailable: return "unavailable";
  }
  return "invalid";
}

}  // namespace floatarm::server::service
