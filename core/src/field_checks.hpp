#pragma once
// Checks of scalar arguments that throw SpecError naming the field, shared by the
// trajectory and servo sources.

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::core::detail {

// "field[i]", built by appending (GCC 12 misreports "[" + std::to_string(i) at -O3).
inline std::string indexed(const char* field, Eigen::Index i) {
  std::string name(field);
  name.append("[").append(std::to_string(i)).append("]");
  return name;
}

inline void require_finite(double value, const char* field) {
  if (!std::isfinite(value)) throw SpecError(field, "must be finite");
}

inline void require_positive(double value, const char* field) {
  // NaN fails `value > 0`; +inf passes (an absent limit).
  if (!(value > 0.0)) throw SpecError(field, "must be > 0");
}

}  // namespace floatarm::core::detail
