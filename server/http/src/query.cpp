#include "floatarm/server/http/query.hpp"

#include <charconv>
#include <cmath>

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {
namespace {

using service::ErrorKind;
using service::ServiceError;

std::optional<std::string> parameter(const httplib::Request& request, const std::string& name) {
  if (!request.has_param(name.c_str())) return std::nullopt;
  return request.get_param_value(name.c_str());
}

}  // namespace

std::optional<double> query_number(const httplib::Request& request, const std::string& name) {
  const auto text = parameter(request, name);
  if (!text) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size() || text->empty()) {
    throw ServiceError(ErrorKind::Malformed, name + ": \"" + *text + "\" is not a number", name);
  }
  if (!std::isfinite(value)) throw ServiceError(ErrorKind::Invalid, name + ": must be finite", name);
  return value;
}

std::optional<std::int64_t> query_integer(const httplib::Request& request, const std::string& name) {
  const auto text = parameter(request, name);
  if (!text) return std::nullopt;
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size() || text->empty()) {
    throw ServiceError(ErrorKind::Malformed, name + ": \"" + *text + "\" is not an integer", name);
  }
  return value;
}

std::optional<store::State> query_state(const httplib::Request& request) {
  const auto text = parameter(request, "state");
  if (!text) return std::nullopt;
  const std::optional<store::State> state = store::state_from_string(*text);
  if (!state) {
    throw ServiceError(ErrorKind::Invalid,
                       "state: \"" + *text + "\" is not one of queued, running, succeeded, failed, cancelled",
                       "state");
  }
  return state;
}

store::Page query_page(const httplib::Request& request, std::uint64_t max_limit) {
  store::Page page;
  if (const auto limit = query_integer(request, "limit")) {
    if (*limit < 1 || static_cast<std::uint64_t>(*limit) > max_limit) {
      throw ServiceError(ErrorKind::Invalid, "limit: must be within [1, " + std::to_string(max_limit) + "]",
                         "limit");
    }
    page.limit = static_cast<std::uint64_t>(*limit);
  }
  if (const auto offset = query_integer(request, "offset")) {
    if (*offset < 0) throw ServiceError(ErrorKind::Invalid, "offset: must be >= 0", "offset");
    page.offset = static_cast<std::uint64_t>(*offset);
  }
  return page;
}

bool wants_csv(const httplib::Request& request) {
  const auto format = parameter(request, "format");
  if (!format || *format == "json") return false;
  if (*format == "csv") return true;
  throw ServiceError(ErrorKind::Invalid, "format: must be \"json\" or \"csv\"", "format");
}

std::int64_t path_id(const httplib::Request& request) {
  const std::string text = request.matches[1];
  std::int64_t id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw ServiceError(ErrorKind::NotFound, "no such id: " + text, "id");
  }
  return id;
}

}  // namespace floatarm::server::http
