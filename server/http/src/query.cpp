#include "floatarm/server/http/query.hpp"

#include <charconv>
#include <cmath>

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {
namespace {

using service::ErrorKind;
using service::ServiceError;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decoding (RFC 3986 §2.1) with '+' as a space (HTML forms, as
// URLSearchParams writes them). nullopt for a bad escape.
std::optional<std::string> decode_component(std::string_view text) {
  std::string decoded;
  decoded.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '+') {
      decoded += ' ';
    } else if (text[i] == '%') {
      if (i + 2 >= text.size()) return std::nullopt;
      const int high = hex_digit(text[i + 1]);
      const int low = hex_digit(text[i + 2]);
      if (high < 0 || low < 0) return std::nullopt;
      decoded += static_cast<char>(high * 16 + low);
      i += 2;
    } else {
      decoded += text[i];
    }
  }
  return decoded;
}

// A name as the error shows it: control bytes escaped, so an error is never cut.
std::string shown(std::string_view name) {
  std::string text;
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      text += "\\x";
      text += kHex[(static_cast<unsigned char>(c) >> 4) & 0xf];
      text += kHex[static_cast<unsigned char>(c) & 0xf];
    } else {
      text += c;
    }
  }
  return text;
}

std::optional<std::string> parameter(const httplib::Request& request, const std::string& name) {
  const std::map<std::string, std::string> parameters = parse_query(request.target);
  const auto found = parameters.find(name);
  if (found == parameters.end()) return std::nullopt;
  return found->second;
}

}  // namespace

std::map<std::string, std::string> parse_query(std::string_view target) {
  std::map<std::string, std::string> parameters;
  const std::size_t question = target.find('?');
  if (question == std::string_view::npos) return parameters;
  std::string_view rest = target.substr(question + 1);
  while (!rest.empty()) {
    const std::size_t amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
    if (pair.empty()) continue;
    const std::size_t equals = pair.find('=');
    const std::optional<std::string> name = decode_component(pair.substr(0, equals));
    const std::optional<std::string> value =
        decode_component(equals == std::string_view::npos ? std::string_view() : pair.substr(equals + 1));
    if (!name || !value) {
      const std::string written = shown(pair.substr(0, equals));
      const std::string field = written.empty() ? "query" : written;
      throw ServiceError(ErrorKind::Malformed, field + ": a bad percent-escape in the query", field);
    }
    if (name->empty()) {
      throw ServiceError(ErrorKind::Malformed, "query: a parameter without a name (\"=" + shown(*value) + "\")",
                         "query");
    }
    if (!parameters.emplace(*name, *value).second) {
      throw ServiceError(ErrorKind::Malformed, shown(*name) + ": given twice in the query", shown(*name));
    }
  }
  return parameters;
}

void check_query_names(const httplib::Request& request, const std::vector<std::string_view>& known) {
  for (const auto& [name, value] : parse_query(request.target)) {
    bool is_known = false;
    for (const std::string_view k : known) is_known = is_known || name == k;
    if (is_known) continue;
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    throw ServiceError(ErrorKind::Malformed,
                       shown(name) + ": unknown query parameter" +
                           (list.empty() ? " (this endpoint takes none)" : " (this endpoint takes " + list + ")"),
                       shown(name));
  }
}

std::optional<double> query_number(const httplib::Request& request, const std::string& name) {
  const auto text = parameter(request, name);
  if (!text) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size() || text->empty()) {
    throw ServiceError(ErrorKind::Malformed, name + ": \"" + shown(*text) + "\" is not a number", name);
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
    throw ServiceError(ErrorKind::Malformed, name + ": \"" + shown(*text) + "\" is not an integer", name);
  }
  return value;
}

std::optional<store::State> query_state(const httplib::Request& request) {
  const auto text = parameter(request, "state");
  if (!text) return std::nullopt;
  const std::optional<store::State> state = store::state_from_string(*text);
  if (!state) {
    throw ServiceError(ErrorKind::Invalid,
                       "state: \"" + shown(*text) + "\" is not one of queued, running, succeeded, failed, cancelled",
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
