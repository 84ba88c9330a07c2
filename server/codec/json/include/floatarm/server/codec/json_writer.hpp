#pragma once
// Encoding of core numeric types as JSON arrays.

#include "floatarm/core/types.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

Json vector_to_json(const Eigen::Ref<const core::VecX>& values);  // [v0, v1, ...]
Json vec3_to_json(const core::Vec3& value);                       // [x, y, z]
Json matrix_to_json(const core::MatX& matrix);                    // rows: [[...], ...]
// An optional bound: ±infinity (no bound) is written as null.
Json bound_to_json(double value);

}  // namespace floatarm::server::codec
