#include "floatarm/server/codec/json_writer.hpp"

#include <cmath>

namespace floatarm::server::codec {

Json vector_to_json(const Eigen::Ref<const core::VecX>& values) {
  Json array = Json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) array.push_back(values(i));
  return array;
}

Json vec3_to_json(const core::Vec3& value) { return vector_to_json(value); }

Json matrix_to_json(const core::MatX& matrix) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < matrix.rows(); ++r)
    rows.push_back(vector_to_json(matrix.row(r).transpose()));
  return rows;
}

Json bound_to_json(double value) { return std::isinf(value) ? Json(nullptr) : Json(value); }

}  // namespace floatarm::server::codec
