#pragma once
// Query parameters read strictly: a number that is not one is Malformed (400),
// a value out of range or an unknown state is Invalid (422), each naming the
// parameter.

#include <cstdint>
#include <optional>
#include <string>

#include <httplib.h>

#include "floatarm/server/store/store.hpp"

namespace floatarm::server::http {

std::optional<double> query_number(const httplib::Request& request, const std::string& name);
std::optional<std::int64_t> query_integer(const httplib::Request& request, const std::string& name);
std::optional<store::State> query_state(const httplib::Request& request);
// limit in [1, max_limit] (default 100), offset >= 0 (default 0).
store::Page query_page(const httplib::Request& request, std::uint64_t max_limit = 1000);
bool wants_csv(const httplib::Request& request);  // ?format=csv (json is the default)
std::int64_t path_id(const httplib::Request& request);  // the (\d+) of the route

}  // namespace floatarm::server::http
