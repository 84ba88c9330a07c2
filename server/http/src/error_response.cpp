#include "floatarm/server/http/error_response.hpp"

namespace floatarm::server::http {
namespace {

const char* reason_phrase(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 403: return "Forbidden";
    case 408: return "Request Timeout";
    case 411: return "Length Required";
    case 413: return "Payload Too Large";
    case 414: return "URI Too Long";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 505: return "HTTP Version Not Supported";
    default: return "Error";
  }
}

}  // namespace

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

std::string refusal_response(int status, const std::string& json_body) {
  std::string response = "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) + "\r\n";
  response += "Content-Type: application/json\r\n";
  response += "Content-Length: " + std::to_string(json_body.size()) + "\r\n";
  if (status == 503) response += "Retry-After: 1\r\n";
  response += "Connection: close\r\n\r\n";
  response += json_body;
  return response;
}

}  // namespace floatarm::server::http
