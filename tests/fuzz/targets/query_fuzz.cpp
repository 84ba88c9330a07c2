// http::parse_query on any request target. Properties: it refuses only with
// the API's ServiceError (a 400 naming the parameter); what it accepts,
// written back with every byte percent-encoded, parses to the same
// parameters (the round trip).
#include <map>
#include <string>
#include <string_view>

#include "floatarm/server/http/query.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "fuzz_support.hpp"

namespace http = floatarm::server::http;

namespace {

std::string percent_encoded(std::string_view text) {
  constexpr char kHex[] = "0123456789ABCDEF";
  std::string encoded;
  for (const char c : text) {
    encoded += '%';
    encoded += kHex[(static_cast<unsigned char>(c) >> 4) & 0xf];
    encoded += kHex[static_cast<unsigned char>(c) & 0xf];
  }
  return encoded;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string target = "/x?" + std::string(floatarm::fuzz::as_text(data, size));
  std::map<std::string, std::string> parameters;
  try {
    parameters = http::parse_query(target);
  } catch (const floatarm::server::service::ServiceError& e) {
    if (e.field().empty()) floatarm::fuzz::finding("a query refusal that names no parameter", e.what());
    return 0;
  } catch (const std::exception& e) {
    floatarm::fuzz::finding("parse_query threw an undocumented exception", e.what());
  }
  std::string written = "/x?";
  for (const auto& [name, value] : parameters) {
    written += percent_encoded(name) + "=" + percent_encoded(value) + "&";
  }
  const std::map<std::string, std::string> again = floatarm::fuzz::must_succeed(
      "parsing the query parse_query's own result was written as", [&] { return http::parse_query(written); });
  if (again != parameters) floatarm::fuzz::finding("the query's round trip changed it", written);
  return 0;
}
