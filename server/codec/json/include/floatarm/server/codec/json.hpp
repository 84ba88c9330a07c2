#pragma once
// The JSON value type of the codec. ordered_json keeps members in the order
// they are written, so encoded documents read like the format description.

#include <cmath>

#include <nlohmann/json.hpp>

namespace floatarm::server::codec {

using Json = nlohmann::ordered_json;

// JSON has no NaN or infinity: a non-finite number is written as null.
inline Json number_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

}  // namespace floatarm::server::codec
