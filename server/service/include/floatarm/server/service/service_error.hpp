#pragma once
// The domain errors of the services, each with the field it is about. The
// HTTP layer maps a kind to a status in one function (http/error_response);
// the services never know about HTTP.

#include <stdexcept>
#include <string>
#include <string_view>

namespace floatarm::server::service {

enum class ErrorKind {
  Malformed,     // not JSON at all, or a query parameter that is not a number
  Invalid,       // a value the codec refused (type, range, unknown field)
  NotFound,      // no such job, sweep or study
  Conflict,      // the thing is in the wrong state for the request
  TooLarge,      // more points than the server accepts in one sweep
  QueueFull,     // the bounded queue is full
  Unavailable,   // shutting down
};

std::string_view to_string(ErrorKind kind);

class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorKind kind, const std::string& message, std::string field = "")
      : std::runtime_error(message), kind_(kind), field_(std::move(field)) {}
  ErrorKind kind() const { return kind_; }
  const std::string& field() const { return field_; }

 private:
  ErrorKind kind_;
  std::string field_;
};

}  // namespace floatarm::server::service
