#pragma once
// The JSON value type of the codec. ordered_json keeps members in the order
// they are written, so encoded documents read like the format description.

#include <nlohmann/json.hpp>

namespace floatarm::server::codec {

using Json = nlohmann::ordered_json;

}  // namespace floatarm::server::codec
