#pragma once
// Query parameters read strictly from the raw request target: a name the
// endpoint does not take, a name given twice, no name ("?=1", field
// "query"), a bad percent-escape or a value
// that is not a number is Malformed (400); a value out of range or an unknown
// state is Invalid (422). Each error names the parameter as the user wrote it.
// A value keeps every byte after the first '=': "?limit=abc=2" is the value
// "abc=2", not a number.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <httplib.h>

#include "floatarm/server/store/store.hpp"

namespace floatarm::server::http {

// The parameters of `target` (the part after '?'), decoded ('+' is a space).
// Throws ServiceError (Malformed) for a repeated name or a bad escape.
std::map<std::string, std::string> parse_query(std::string_view target);

// Refuses a parameter that is not in `known`, naming it and the known ones.
void check_query_names(const httplib::Request& request, const std::vector<std::string_view>& known);

std::optional<double> query_number(const httplib::Request& request, const std::string& name);
std::optional<std::int64_t> query_integer(const httplib::Request& request, const std::string& name);
std::optional<store::State> query_state(const httplib::Request& request);
// limit in [1, max_limit] (default 100), offset >= 0 (default 0).
store::Page query_page(const httplib::Request& request, std::uint64_t max_limit = 1000);
bool wants_csv(const httplib::Request& request);  // ?format=csv (json is the default)
std::int64_t path_id(const httplib::Request& request);  // the (\d+) of the route

}  // namespace floatarm::server::http
